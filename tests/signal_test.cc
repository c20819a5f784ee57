// Ctrl-C, kill and a closed terminal during a job: exit 128 + the signal, one last line on
// stderr, the unfinished output removed and the old one kept (plugins/base/signal_exit.h).
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;
using testing::slurp;

class Signals : public testing::CliTest {
 protected:
  // `gymsim ARGS` in the background, sent `signal` after `after` seconds; its exit status
  int interrupted(const std::string& args, int signal, double after) {
    const fs::path code = dir_ / "code";
    const std::string cmd = "cd " + dir_.string() + " && { " + GYMSIM_EXE + " " + args +
                            " >/dev/null 2>" + (dir_ / "stderr").string() + " & p=$!; sleep " +
                            std::to_string(after) + "; kill -" + std::to_string(signal) +
                            " $p; wait $p; echo $? >" + code.string() + "; }";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    return std::stoi(slurp(code));
  }
};

TEST_F(Signals, AnInterruptedJobLeavesTheOldOutputAndNoTemporary) {
  const std::string free = model_path("scenarios/free-grm1-case1.xml");
  write("old.csv", "the old sweep\n");
  const std::vector<std::pair<std::string, std::string>> jobs = {
      {"run " + free + " --duration 500 --out run", ""},
      {"render " + free + " --duration 60 --size 320x240 -o v.mp4", "v.mp4"},
      {"sweep " + free + " --duration 200 --vary initial.qvel.0=7:8:20 -o old.csv", "old.csv"},
  };
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    for (const auto& [args, file] : jobs) {
      EXPECT_EQ(interrupted(args, signal, 1.5), 128 + signal) << args;
      const std::string err = slurp(dir_ / "stderr");
      EXPECT_NE(err.find("gymsim: interrupted by SIG"), std::string::npos) << err;
      EXPECT_EQ(err.back(), '\n');
      EXPECT_EQ(err.find('\n', err.find("gymsim: interrupted")), err.size() - 1) << "the last line";
      EXPECT_FALSE(fs::exists(dir_ / "run")) << args;
      EXPECT_FALSE(fs::exists(dir_ / "v.mp4")) << args;
      EXPECT_EQ(slurp(dir_ / "old.csv"), "the old sweep\n");
      for (const auto& e : fs::recursive_directory_iterator(dir_))
        EXPECT_NE(e.path().extension(), ".partial") << args << ": " << e.path();
    }
  }
}

}  // namespace
}  // namespace gymsim
