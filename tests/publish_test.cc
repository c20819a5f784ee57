// Outputs published whole: temporaries of one writer each, stale ones removed, a run directory
// replaced as one, and what a second writer, a full disk (ulimit -f) or kill -9 leaves behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "plugins/base/atomic_file.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::CliTest;
using testing::model_path;
using testing::Result;
using testing::slurp;
namespace fs = std::filesystem;

const std::string kFree = model_path("scenarios/free-grm1-case1.xml");

class Publish : public CliTest {
 protected:
  // every file under DIR (relative name => contents)
  std::map<std::string, std::string> contents(const fs::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = slurp(e.path());
    return files;
  }
  // the entries of dir_ that are temporaries of some writer
  std::vector<std::string> temporaries() {
    std::vector<std::string> found;
    for (const auto& e : fs::recursive_directory_iterator(dir_))
      if (e.path().extension() == ".partial") found.push_back(e.path().string());
    return found;
  }
  // runs the shell COMMANDS (one per writer) at once; their exit statuses
  std::vector<int> at_once(const std::vector<std::string>& commands) {
    std::string script;
    for (size_t i = 0; i < commands.size(); ++i)
      script += "(" + commands[i] + "; echo $? > " + rc(i) + ") >/dev/null 2>&1 & ";
    script += "wait";
    EXPECT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
    std::vector<int> codes;
    for (size_t i = 0; i < commands.size(); ++i) codes.push_back(std::stoi(slurp(rc(i))));
    return codes;
  }
  std::string rc(size_t i) { return (dir_ / ("writer" + std::to_string(i) + ".rc")).string(); }
  std::string gymsim_exe() { return GYMSIM_EXE; }
  // runs `gymsim ARGS` under a shell with a file size limit of KIB KiB (ulimit -f)
  Result gymsim_limited(int kib, const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string script = "ulimit -f " + std::to_string(kib) + "; exec " + gymsim_exe() + " " +
                               args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(("bash -c '" + script + "'").c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }
};

// the rows of a CSV, each split into cells
std::vector<std::vector<std::string>> rows(const std::string& text) {
  std::vector<std::vector<std::string>> out;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::vector<std::string> cells;
    std::stringstream cell(line);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

// one run's files: every row whole, the trajectory starting where the summary says, the sections
// the summary counts
void expect_one_run(const fs::path& dir) {
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  const auto trajectory = rows(slurp(dir / "trajectory.csv"));
  const auto sections = rows(slurp(dir / "sections.csv"));
  ASSERT_GE(trajectory.size(), 2u);
  for (const auto& row : trajectory) ASSERT_EQ(row.size(), trajectory[0].size());
  for (const auto& row : sections) ASSERT_EQ(row.size(), sections[0].size());
  EXPECT_EQ(std::stod(trajectory[1][4]), summary["settings"]["initial.qvel"][0].get<double>());
  // the last row's time as the CSV prints it (%.17g): measured 2.2e-13 off the duration, the
  // step grid's summed rounding; 1e-9 s is far below one step
  EXPECT_NEAR(std::stod(trajectory.back()[0]), summary["duration"].get<double>(), 1e-9);
  EXPECT_EQ(static_cast<long>(sections.size()) - 1, summary["sections"].get<long>());
}

TEST_F(Publish, EachWriterHasItsOwnTemporaryInTheTargetsFolder) {
  const std::string target = (dir_ / "out.csv").string();
  const std::string a = temporary_name(target), b = temporary_name(target);
  EXPECT_NE(a, b);
  EXPECT_EQ(fs::path(a).parent_path(), dir_);
  EXPECT_EQ(a.rfind(target + ".", 0), 0u) << a;
  EXPECT_NE(a.find("." + std::to_string(getpid()) + "."), std::string::npos) << a;
  EXPECT_EQ(fs::path(a).extension(), ".partial");
}

TEST_F(Publish, StaleTemporariesOfEndedWritersAreRemovedOthersKept) {
  const std::string target = (dir_ / "run").string();
  const std::string mine = temporary_name(target);  // this process is alive
  std::string dead = mine;
  dead.replace(dead.find("." + std::to_string(getpid()) + "."), std::to_string(getpid()).size() + 2,
               ".999999999.");
  const std::string other_host = target + ".another-host.1.0123abcd.partial";
  const std::string other_name = (dir_ / "run2").string() + dead.substr(target.size());
  for (const std::string& p : {mine, dead, other_host, other_name}) {
    fs::create_directories(p);
    std::ofstream(p + "/file") << "x";
  }
  std::ofstream(target + ".csv") << "a user's file";
  remove_stale_temporaries(target);
  EXPECT_TRUE(fs::exists(mine));
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(other_host));
  EXPECT_TRUE(fs::exists(other_name));
  EXPECT_TRUE(fs::exists(target + ".csv"));
}

TEST_F(Publish, ADirectoryIsReplacedWholeOrNotAtAll) {
  const fs::path target = dir_ / "run";
  const auto owned = [](const fs::path& entry) {
    return entry.filename() == "notes.txt" ? std::string("notes.txt") : std::string();
  };
  {
    AtomicDirectory d(target.string(), owned);
    std::ofstream(d.staging() + "/a") << "old a";
    std::ofstream(d.staging() + "/b") << "old b";
    d.commit();
  }
  {  // abandoned: the old directory stays as it was, the temporary goes
    AtomicDirectory d(target.string(), owned);
    std::ofstream(d.staging() + "/a") << "new a";
  }
  EXPECT_EQ(contents(target), (std::map<std::string, std::string>{{"a", "old a"}, {"b", "old b"}}));
  EXPECT_TRUE(temporaries().empty());
  {
    AtomicDirectory d(target.string(), owned);
    std::ofstream(d.staging() + "/a") << "new a";
    d.commit();
  }
  EXPECT_EQ(contents(target), (std::map<std::string, std::string>{{"a", "new a"}}));
  EXPECT_TRUE(temporaries().empty());
  // a folder holding something the writer did not write is never replaced
  std::ofstream(target / "notes.txt") << "mine";
  try {
    AtomicDirectory d(target.string(), owned);
    ADD_FAILURE() << "replaced a folder with a foreign file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("it holds notes.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(slurp(target / "notes.txt"), "mine");
}

TEST_F(Publish, AFileWhoseRenameFailsLeavesNoTemporary) {
  const fs::path target = dir_ / "out.csv";
  AtomicFile f(target.string());
  f.write("a,b\n");
  fs::create_directories(target / "in-the-way");  // the rename cannot replace a directory
  EXPECT_THROW(f.commit(), std::runtime_error);
  EXPECT_TRUE(temporaries().empty());
  EXPECT_THROW(AtomicFile(target.string()), std::runtime_error);  // refused before writing
  EXPECT_TRUE(temporaries().empty());
}

TEST_F(Publish, TwoRunsIntoOneDirectoryLeaveOneWholeRun) {
  const fs::path out = dir_ / "X";
  const std::string run = gymsim_exe() + " run " + kFree + " --duration 20 --out " + out.string();
  for (int round = 0; round < 3; ++round) {
    const auto codes = at_once({run, run + " --set initial.qvel.0=7.0"});
    EXPECT_EQ(codes, (std::vector<int>{0, 0}));
    expect_one_run(out);
    EXPECT_TRUE(temporaries().empty());
  }
}

TEST_F(Publish, TwoSweepsIntoOneFileLeaveOneWholeGrid) {
  const fs::path csv = dir_ / "same.csv";
  const std::string sweep =
      gymsim_exe() + " sweep " + kFree + " --duration 2 --threads 1 -o " + csv.string();
  const auto codes =
      at_once({sweep + " --vary initial.qvel.0=7:7.5:6", sweep + " --vary initial.qvel.0=8:8.5:7"});
  EXPECT_EQ(codes, (std::vector<int>{0, 0}));
  const auto table = rows(slurp(csv));
  ASSERT_TRUE(table.size() == 7 || table.size() == 8) << table.size();
  for (const auto& row : table) EXPECT_EQ(row.size(), table[0].size());
  EXPECT_TRUE(temporaries().empty());
}

TEST_F(Publish, TwoRendersIntoOneFileLeaveOneWholeVideo) {
  const fs::path mp4 = dir_ / "same.mp4";
  const std::string render =
      gymsim_exe() + " render " + kFree + " --size 320x240 -o " + mp4.string() + " --duration ";
  const std::string a = (dir_ / "a.json").string(), b = (dir_ / "b.json").string();
  const auto codes = at_once({render + "1 >" + a, render + "2 >" + b});
  EXPECT_EQ(codes, (std::vector<int>{0, 0}));
  // the file is one of the two videos, whole: its size is what one of them wrote
  const auto size = static_cast<long long>(fs::file_size(mp4));
  const long long bytes_a = nlohmann::json::parse(slurp(a))["bytes"];
  const long long bytes_b = nlohmann::json::parse(slurp(b))["bytes"];
  EXPECT_TRUE(size == bytes_a || size == bytes_b) << size << " " << bytes_a << " " << bytes_b;
  EXPECT_TRUE(temporaries().empty());
}

// a file size limit (ulimit -f) fails a write as a full disk does
TEST_F(Publish, AFullDiskLeavesThePreviousResultsAsTheyWere) {
  const fs::path out = dir_ / "run", csv = dir_ / "sweep.csv", mp4 = dir_ / "v.mp4";
  ASSERT_EQ(gymsim("run " + kFree + " --duration 2 --out " + out.string()).code, 0);
  ASSERT_EQ(
      gymsim("sweep " + kFree + " --duration 1 --vary initial.qvel.0=7:8:2 -o " + csv.string())
          .code,
      0);
  ASSERT_EQ(gymsim("render " + kFree + " --duration 0.5 --size 320x240 -o " + mp4.string()).code,
            0);
  const auto before_run = contents(out);
  const std::string before_csv = slurp(csv), before_mp4 = slurp(mp4);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + kFree + " --duration 100 --out " + out.string(), "trajectory.csv"},
      {"sweep " + kFree + " --duration 1 --vary initial.qvel.0=7:8:2000 -o " + csv.string(),
       csv.string()},
      {"render " + kFree + " --duration 20 --size 640x480 -o " + mp4.string(), mp4.string()},
  };
  for (const auto& [args, file] : cases) {
    const Result r = gymsim_limited(64, args);
    EXPECT_NE(r.code, 0) << args;
    // after the progress lines, one error line
    const size_t last = r.err.rfind('\n', r.err.size() - 2) + 1;
    EXPECT_EQ(r.err.find("gymsim: "), last) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_EQ(contents(out), before_run);
  EXPECT_EQ(slurp(csv), before_csv);
  EXPECT_EQ(slurp(mp4), before_mp4);
  EXPECT_TRUE(temporaries().empty());
}

// kill -9 at any moment: the old run stays whole, and the next run removes what the killed
// one left. One kill lands at once (the run still loading, nothing written); the others once
// its files exist, 0, 0.2 and 0.6 s later, so that each lands while the run writes: its files
// were there, in their temporary (*.partial) folder, at the moment of the kill (listed just
// before it), and the run had not ended by itself (killed: exit status 137).
TEST_F(Publish, AKilledRunLeavesTheOldRunAndTheNextCleansUp) {
  const fs::path out = dir_ / "run";
  const fs::path listing = dir_ / "at-the-kill";
  ASSERT_EQ(gymsim("run " + kFree + " --duration 2 --out " + out.string()).code, 0);
  const auto before = contents(out);
  const std::string writing = "find " + dir_.string() + " -name \"trajectory.csv.*.partial\"";
  for (const char* delay : {"", "0", "0.2", "0.6"}) {
    const bool mid_write = *delay != '\0';
    // waits (at most 20 s) for the run's files to appear, then the delay
    const std::string wait_for_write = mid_write ? "for i in $(seq 2000); do [ -n \"$(" + writing +
                                                       ")\" ] && break; sleep 0.01; "
                                                       "done; sleep " +
                                                       std::string(delay) + "; "
                                                 : "";
    const std::string script = gymsim_exe() + " run " + kFree + " --duration 1000 --out " +
                               out.string() + " 2>/dev/null & p=$!; " + wait_for_write + writing +
                               " > " + listing.string() + "; kill -9 $p; wait $p; exit $?";
    const int status = std::system(("bash -c '" + script + "'").c_str());
    ASSERT_TRUE(WIFEXITED(status)) << delay;
    EXPECT_EQ(WEXITSTATUS(status), 128 + 9) << delay << ": the run was not killed";
    if (mid_write) {
      EXPECT_NE(slurp(listing).find("trajectory.csv"), std::string::npos)
          << delay << ": no run was being written at the kill";
    }
    EXPECT_EQ(contents(out), before) << delay;
  }
  fs::remove(listing);
  ASSERT_EQ(gymsim("run " + kFree + " --duration 3 --out " + out.string()).code, 0);
  expect_one_run(out);
  EXPECT_TRUE(temporaries().empty());
}

}  // namespace
}  // namespace gymsim
