// gymsim plot, table-driven: bad input and failures are one line on stderr and exit 1, leave the
// output as it was (absent, or byte for byte what it held) and no temporary; the figure set is
// published whole, also with two plots at once; stale temporaries are removed, live ones kept.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "plugins/sim/run_files.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::CliTest;
using testing::model_path;
using testing::Result;
using testing::slurp;

const char* const kFigures[] = {"inputs.png", "period.png", "phase.png", "poincare.png"};

// every entry under `root` with its bytes ("<dir>" for a folder); {"" => bytes} for a file, empty
// when nothing is there
std::map<std::string, std::string> snapshot(const fs::path& root) {
  std::map<std::string, std::string> entries;
  if (fs::is_regular_file(root)) entries[""] = slurp(root);
  if (!fs::is_directory(root)) return entries;
  for (const auto& e : fs::recursive_directory_iterator(root))
    entries[fs::relative(e.path(), root).string()] = e.is_directory() ? "<dir>" : slurp(e.path());
  return entries;
}

// the .partial entries under root
std::vector<std::string> partials(const fs::path& root) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".partial") found.push_back(e.path().string());
  return found;
}

std::string hostname() {
  char name[256] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

// $GYMSIM_PYTHON for the life of the object (unchanged when empty)
class PythonOverride {
 public:
  explicit PythonOverride(const std::string& python) : set_(!python.empty()) {
    if (set_) setenv("GYMSIM_PYTHON", python.c_str(), 1);
  }
  ~PythonOverride() {
    if (set_) unsetenv("GYMSIM_PYTHON");
  }

 private:
  bool set_;
};

class Plot : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    run_ = dir_ / "run";
    const Result r = gymsim("run " + model_path("scenarios/free-grm1-case1.xml") +
                            " --duration 2 --out " + run_.string());
    ASSERT_EQ(r.code, 0) << r.err;
  }

  // a copy of the run directory
  fs::path copy_run(const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::copy(run_, copy, fs::copy_options::recursive);
    return copy;
  }

  // an executable shell script dir_/name
  std::string script(const std::string& name, const std::string& body) {
    const fs::path p = write(name, "#!/bin/sh\n" + body + "\n");
    fs::permissions(p, fs::perms::owner_exec, fs::perm_options::add);
    return p.string();
  }

  // python3 with matplotlib, its Figure.savefig doing `fault` (Python) on the third figure
  std::string python_failing_third_figure(const std::string& name, const std::string& fault) {
    return script(name, std::string("exec ") + GYMSIM_PYTHON + " -c '" + R"(import os, runpy, sys
import matplotlib.figure
save, calls = matplotlib.figure.Figure.savefig, []
def savefig(self, *args, **kwargs):
    calls.append(1)
    if len(calls) == 3:
        )" + fault + R"(
    return save(self, *args, **kwargs)
matplotlib.figure.Figure.savefig = savefig
sys.argv = sys.argv[1:]
sys.path.insert(0, os.path.dirname(sys.argv[0]))
runpy.run_path(sys.argv[0], run_name="__main__"))" +
                            "' \"$@\"");
  }

  // a change to a copy of the run, and what the refusal to plot the copy says
  struct Edit {
    std::string name;
    std::function<void(const fs::path&)> edit;
    std::string says;
  };
  void expect_edits_refused(const std::vector<Edit>& edits) {
    for (const Edit& e : edits) {
      const fs::path copy = copy_run(e.name);
      e.edit(copy);
      expect_refused(copy.string(), e.says, copy / "figures");
    }
  }

  // `gymsim plot ARGS` is refused: exit 1, one line saying `says`, `out` as it was before
  // (absent when it was) and no temporary left anywhere
  void expect_refused(const std::string& args, const std::string& says, const fs::path& out,
                      const std::string& python = "") {
    const auto before = snapshot(out);
    const PythonOverride env(python);
    const Result r = expect_one_line_error("plot " + args, says, before.empty() ? out : fs::path());
    EXPECT_EQ(r.code, 1) << args << "\n" << r.err;
    EXPECT_EQ(snapshot(out), before) << args;
    EXPECT_EQ(partials(dir_), std::vector<std::string>()) << args;
  }

  // out holds the four figures of the run, each a PNG
  void expect_figures(const fs::path& out) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, std::vector<std::string>(std::begin(kFigures), std::end(kFigures)));
    for (const std::string& name : names)
      EXPECT_EQ(slurp(out / name).rfind("\x89PNG\r\n\x1a\n", 0), 0u) << name;
  }

  // an old figure set in out: a PNG name each, with bytes that are no PNG
  void old_figures(const fs::path& out) {
    for (const char* name : kFigures)
      write(fs::relative(out / name, dir_), "old " + std::string(name));
  }

  fs::path run_;
};

// the CSV at `path` with the cell on line `line` (1: the header) under `column` set to `value`
void set_cell(const fs::path& path, int line, const std::string& column, const std::string& value) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream text(slurp(path));
  for (std::string row; std::getline(text, row);) {
    rows.emplace_back();
    std::istringstream cells(row);
    for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
  }
  const auto& header = rows.at(0);
  const size_t j = std::find(header.begin(), header.end(), column) - header.begin();
  rows.at(line - 1).at(j) = value;
  std::ofstream out(path);
  for (const auto& row : rows) {
    for (size_t i = 0; i < row.size(); ++i) out << (i ? "," : "") << row[i];
    out << "\n";
  }
}

// the cell of the CSV at `path` on line `line` under `column`
std::string cell(const fs::path& path, int line, const std::string& column) {
  std::istringstream text(slurp(path));
  std::string header, row;
  std::getline(text, header);
  for (int i = 2; i <= line; ++i) std::getline(text, row);
  const auto index = [](const std::string& r, size_t j) {
    std::istringstream cells(r);
    std::string c;
    for (size_t i = 0; i <= j; ++i) std::getline(cells, c, ',');
    return c;
  };
  size_t j = 0;
  while (index(header, j) != column) ++j;
  return index(row, j);
}

TEST_F(Plot, BadTimeWindowsAreOneLineErrors) {
  const fs::path out = run_ / "figures";
  struct Case {
    std::string args, says;
  };
  const std::vector<Case> cases = {
      {"--to inf", "--to must be a finite time [s], not inf"},
      {"--from=-inf", "--from must be a finite time [s], not -inf"},
      {"--from nan", "--from must be a finite time [s], not nan"},
      {"--from 0.5 --to nan", "--to must be a finite time [s], not nan"},
      {"--from 1.5 --to 1.5", "--from 1.5 must be before --to 1.5"},
      {"--from 3", "--from 3.0 must be before --to"},
      {"--from 0.5 --to 0.501", "holds fewer than two samples"},
      {"--out ''", "--out must name a directory"},
  };
  for (const Case& c : cases) expect_refused(run_.string() + " " + c.args, c.says, out);
}

TEST_F(Plot, BadNumbersInTheLogsAreOneLineErrors) {
  const std::vector<Edit> cases = {
      {"nan", [](const fs::path& r) { set_cell(r / "trajectory.csv", 5, "q1", "nan"); },
       "trajectory.csv: line 5, column q1: 'nan' is not a finite number"},
      {"inf", [](const fs::path& r) { set_cell(r / "sections.csv", 3, "qd2", "inf"); },
       "sections.csv: line 3, column qd2: 'inf' is not a finite number"},
      {"minus-inf", [](const fs::path& r) { set_cell(r / "trajectory.csv", 9, "u3", "-inf"); },
       "trajectory.csv: line 9, column u3: '-inf' is not a finite number"},
      {"not-a-number", [](const fs::path& r) { set_cell(r / "trajectory.csv", 4, "qd1", "1.2.3"); },
       "trajectory.csv: line 4, column qd1: '1.2.3' is not a number"},
      {"empty", [](const fs::path& r) { set_cell(r / "sections.csv", 2, "q2", ""); },
       "sections.csv: line 2, column q2: the cell is empty"},
  };
  expect_edits_refused(cases);
}

TEST_F(Plot, TimeThatDoesNotIncreaseIsAOneLineError) {
  const std::vector<Edit> cases = {
      {"backwards", [](const fs::path& r) { set_cell(r / "trajectory.csv", 6, "t", "0.001"); },
       "trajectory.csv: line 6, column t: 0.001 s is not after"},
      {"standing-still",
       [](const fs::path& r) {
         set_cell(r / "sections.csv", 3, "t", cell(r / "sections.csv", 2, "t"));
       },
       "(time must increase)"},
  };
  expect_edits_refused(cases);
}

TEST_F(Plot, MissingAndBrokenFilesAreOneLineErrors) {
  const auto cut_mid_line = [](const fs::path& p, int line) {
    const std::string text = slurp(p);
    size_t at = 0;
    for (int i = 1; i < line; ++i) at = text.find('\n', at) + 1;
    std::ofstream(p, std::ios::trunc) << text.substr(0, at + 12);
  };
  const std::vector<Edit> cases = {
      {"truncated", [&](const fs::path& r) { cut_mid_line(r / "trajectory.csv", 20); },
       "trajectory.csv: line 20 has"},
      {"no-trajectory", [](const fs::path& r) { fs::remove(r / "trajectory.csv"); },
       "trajectory.csv: no such file"},
      {"empty-sections", [](const fs::path& r) { std::ofstream(r / "sections.csv").flush(); },
       "sections.csv: empty file"},
      {"no-summary", [](const fs::path& r) { fs::remove(r / "summary.json"); },
       "summary.json: no such file"},
      {"broken-summary", [](const fs::path& r) { std::ofstream(r / "summary.json") << "{\"a\":"; },
       "summary.json: not valid JSON"},
  };
  expect_edits_refused(cases);
  expect_refused((dir_ / "nowhere").string(), "no such run directory", dir_ / "nowhere");
}

TEST_F(Plot, AnInterpreterThatFailsIsOneLine) {
  struct Case {
    std::string python, says;
  };
  const std::vector<Case> cases = {
      {"/bin/false",
       "plot: /bin/false exited with status 1 without a message (is it python3 "
       "with matplotlib?)"},
      {"/bin/true", "plot: /bin/true exited with status 0 without printing the figures' JSON"},
      {(dir_ / "no-such-python").string(), "cannot run " + (dir_ / "no-such-python").string()},
      {script("no-matplotlib", std::string("exec ") + GYMSIM_PYTHON + " -B -S -E \"$@\""),
       "needs python3 with matplotlib and numpy"},
      {script("killed", "kill -9 $$"), "was killed by signal 9"},
      {script("chatty", "echo Traceback >&2; echo 'KeyError: x' >&2; exit 1"),
       "exited with status 1; the last of its 2 line(s) on stderr: KeyError: x"},
      {script("warns", "echo '{\"figures\": []}'; echo 'UserWarning: x' >&2"),
       "wrote on stderr although it exited with status 0: UserWarning: x"},
  };
  for (const Case& c : cases) expect_refused(run_.string(), c.says, run_ / "figures", c.python);
}

TEST_F(Plot, AnOutputThatIsNotAFigureFolderIsLeftAlone) {
  const fs::path file = write("notes.txt", "my notes\n");
  expect_refused(run_.string() + " --out " + file.string(), "notes.txt is not a directory", file);
  const fs::path mine = dir_ / "mine";
  write("mine/phase.png", "not from gymsim");
  write("mine/todo.txt", "buy milk");
  expect_refused(run_.string() + " --out " + mine.string(),
                 "holds 'todo.txt', which gymsim plot did not write", mine);
  fs::create_directories(dir_ / "nested" / "sub");
  expect_refused(run_.string() + " --out " + (dir_ / "nested").string(), "holds 'sub'",
                 dir_ / "nested");
  expect_refused(run_.string() + " --out " + run_.string(), "holds 'sections.csv'", run_);
}

// `run` replaces a run folder's figures/ only when it holds the figures plot draws: the two lists
// are one
TEST(PlotFigures, RunKnowsTheFiguresPlotDraws) {
  const std::string script = slurp(fs::path(GYMSIM_MODELS_DIR) / ".." / "tools" / "plot.py");
  const size_t from = script.find("FIGURES = [");
  ASSERT_NE(from, std::string::npos);
  const std::string list = script.substr(from, script.find(']', from) - from);
  static const std::regex name(R"re(\("([^"]+)", )re");
  std::vector<std::string> drawn;
  for (std::sregex_iterator it(list.begin(), list.end(), name), end; it != end; ++it)
    drawn.push_back((*it)[1]);
  EXPECT_EQ(drawn, run_figure_names());
}

// a plot that fails or is killed after two figures leaves the old figures as they were
TEST_F(Plot, TheOldFiguresSurviveAPlotThatFailsMidway) {
  const fs::path out = dir_ / "figs";
  old_figures(out);
  const auto before = snapshot(out);
  const std::string full =
      python_failing_third_figure("disk-full", "raise OSError(28, \"No space left on device\")");
  expect_refused(run_.string() + " --out " + out.string(),
                 "cannot write " + (out / "period.png").string() + ": No space left on device", out,
                 full);

  const std::string kill = python_failing_third_figure("killed", "os.kill(os.getpid(), 9)");
  {
    const PythonOverride env(kill);
    // one line, but a killed writer leaves its temporary: not expect_one_line_error
    const Result r = gymsim("plot " + run_.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("was killed by signal 9"), std::string::npos) << r.err;
  }
  EXPECT_EQ(snapshot(out), before);
  // what the killed plot drew so far, under its temporary name; the next plot removes it
  const std::vector<std::string> stale = partials(dir_);
  ASSERT_EQ(stale.size(), 1u);
  EXPECT_TRUE(fs::exists(fs::path(stale[0]) / "phase.png"));
  const Result r = gymsim("plot " + run_.string() + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  expect_figures(out);
  EXPECT_EQ(partials(dir_), std::vector<std::string>());
}

TEST_F(Plot, TwoPlotsAtOnceLeaveOneCompleteSet) {
  const fs::path out = dir_ / "figs";
  old_figures(out);
  const auto plot = [&](int i) {
    const std::string tag = (dir_ / ("plot" + std::to_string(i))).string();
    const std::string cmd = std::string(GYMSIM_EXE) + " plot " + run_.string() + " --out " +
                            out.string() + " >" + tag + ".out 2>" + tag + ".err";
    const int status = std::system(cmd.c_str());
    return Result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(tag + ".out"),
                  slurp(tag + ".err")};
  };
  auto a = std::async(std::launch::async, plot, 1);
  auto b = std::async(std::launch::async, plot, 2);
  for (const Result& r : {a.get(), b.get()}) {
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["figures"].size(), 4u);
  }
  expect_figures(out);
  EXPECT_EQ(partials(dir_), std::vector<std::string>());
}

TEST_F(Plot, StaleTemporariesAreRemovedLiveOnesKept) {
  const std::string host = hostname();
  const std::string dead = "figures." + host + ".999999999.deadbeef.partial";  // above pid_max
  const std::string live = "figures." + host + "." + std::to_string(getpid()) + ".0a1b2c3d.partial";
  const std::string elsewhere = "figures.another-host.999999999.deadbeef.partial";
  const std::string other_name = "summary.json." + host + ".999999999.deadbeef.partial";
  for (const std::string& name : {dead, live, elsewhere})
    write(fs::relative(run_ / name / "phase.png", dir_), "drawn by a plot");
  write(fs::relative(run_ / other_name, dir_), "{}");
  const Result r = gymsim("plot " + run_.string());
  ASSERT_EQ(r.code, 0) << r.err;
  expect_figures(run_ / "figures");
  EXPECT_FALSE(fs::exists(run_ / dead));
  EXPECT_TRUE(fs::exists(run_ / live / "phase.png"));
  EXPECT_TRUE(fs::exists(run_ / elsewhere / "phase.png"));
  EXPECT_TRUE(fs::exists(run_ / other_name));
}

}  // namespace
}  // namespace gymsim
