// The fixture of the command-line tests: a private temporary directory, a way
// to run the gymsim executable, and the check of the bad-input contract.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "tests/support/temp_dir.h"

namespace gymsim::testing {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    temp_ = std::make_unique<TempDir>();
    dir_ = temp_->path();
  }
  void TearDown() override { temp_.reset(); }

  // runs `gymsim ARGS`, capturing stdout, stderr and the exit status
  Result gymsim(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = (exe_.empty() ? std::string(GYMSIM_EXE) : exe_) + " " + args + " >" +
                            out.string() + " 2>" + err.string();
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  // writes `text` to dir_/name, making its folders
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }

  // bad input: non-zero exit (`code`, when given), exactly one line on stderr saying what is
  // wrong, and (when given) no `file` left behind, nor any temporary in the test's folder; the
  // result, to check further
  Result expect_one_line_error(const std::string& args, const std::string& says,
                               const fs::path& file = {}, int code = -1) {
    const Result r = gymsim(args);
    EXPECT_NE(r.code, 0) << args;
    if (code >= 0) {
      EXPECT_EQ(r.code, code) << args << "\nstderr: " << r.err;
    }
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("gymsim: ", 0), 0u) << r.err;
    if (!file.empty()) {
      EXPECT_FALSE(fs::exists(file)) << args;
    }
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      EXPECT_NE(e.path().extension(), ".partial") << args << ": " << e.path();
    return r;
  }

  // From here on gymsim runs as the unprivileged user nobody (setpriv), a copy of the executable
  // in the test's folder, which becomes reachable by all (the build tree need not be); for the
  // tests of what permissions refuse, which bind no root
  void run_unprivileged() {
    const fs::path copy = dir_ / "gymsim-unprivileged";
    fs::copy_file(GYMSIM_EXE, copy, fs::copy_options::overwrite_existing);
    fs::permissions(copy, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_exec | fs::perms::others_exec);
    exe_ = "setpriv --reuid=65534 --regid=65534 --clear-groups " + copy.string();
  }

  std::unique_ptr<TempDir> temp_;
  fs::path dir_;     // the test's temporary folder
  std::string exe_;  // how gymsim is run (empty: GYMSIM_EXE)
};

}  // namespace gymsim::testing
