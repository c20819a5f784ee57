// Bad input, table-driven: each case is a command line, what its one stderr line must say, and
// the output that must not appear. Each must exit non-zero with exactly one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::CliTest;
using testing::Result;
namespace fs = std::filesystem;
using testing::model_path;
using testing::slurp;

class BadInput : public CliTest {
 protected:
  // GRM-I with `from` replaced by `to`
  std::string gymnast(const std::string& name, const std::string& from, const std::string& to) {
    std::string xml = slurp(model_path("gymnast-grm1.xml"));
    const size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) xml.replace(at, from.size(), to);
    return write(name, xml).string();
  }
};

TEST_F(BadInput, NumbersAModelMustNotHave) {
  struct Case {
    std::string from, to, says;
  };
  const std::vector<Case> cases = {
      {R"(timestep="0.001")", R"(timestep="0")", "timestep must be a positive, finite time"},
      {R"(timestep="0.001")", R"(timestep="-0.001")", "timestep must be a positive, finite time"},
      {R"(timestep="0.001")", R"(timestep="nan")", "it contains a NaN"},
      {R"(gravity="0 0 -9.81")", R"(gravity="0 nan -9.81")", "it contains a NaN"},
      {R"(gravity="0 0 -9.81")", R"(gravity="0 0 -inf")", "non-finite number: option gravity"},
      {R"(<body name="link1">)", R"(<body name="link1" pos="nan 0 0">)", "it contains a NaN"},
      {R"(axis="0 -1 0")", R"(axis="0 -1 nan")", "it contains a NaN"},
      {R"(<body name="link1">)", R"(<body name="link1" pos="1e400 0 0">)",
       "problem reading attribute 'pos'"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string model =
        gymnast("bad" + std::to_string(i) + ".xml", cases[i].from, cases[i].to);
    expect_one_line_error("shoot " + model + " --qd1 7.483", cases[i].says);
    const auto out = dir_ / ("run" + std::to_string(i));
    expect_one_line_error("run " + model + " --duration 1 --out " + out.string(), cases[i].says,
                          out);
  }
}

TEST_F(BadInput, TimesThatWouldRunForeverOrAreNotNumbers) {
  const std::string state = " --state=-3.14159265358979,0,0,7.483,-0.278,4.383";
  const std::string model = model_path("gymnast-grm1.xml");
  expect_one_line_error("lyapunov " + model + state + " --duration 1e308", "--duration");
  expect_one_line_error("lyapunov " + model + state + " --transient 1e308", "--transient");
  expect_one_line_error("lyapunov " + model + state + " --duration nan", "--duration");
  const auto png = dir_ / "snap.png";
  expect_one_line_error("render " + model_path("scenarios/free-grm1-case1.xml") + " --snapshot " +
                            png.string() + " --snapshot-time nan",
                        "--snapshot-time", png);
}

// every point of a sweep is checked before the first run, not only the first one
TEST_F(BadInput, EverySweepPointIsCheckedBeforeAnyRun) {
  const auto csv = dir_ / "sweep.csv";
  const std::string sweep =
      "sweep " + model_path("scenarios/free-grm1-case1.xml") + " --duration 1 -o " + csv.string();
  expect_one_line_error(sweep + " --vary section.joint=0:5:3", "sweep point 1 (section.joint=2.5)",
                        csv);
  expect_one_line_error(sweep + " --vary run.duration=1:-1:3", "sweep point 2 (run.duration=-1)",
                        csv);
  expect_one_line_error(sweep + " --vary run.log_dt=0:-1:2", "sweep point 1 (run.log_dt=-1)", csv);
}

// an empty output name is an error, not the default directory
TEST_F(BadInput, AnEmptyOutputNameIsNotTheDefault) {
  expect_one_line_error(
      "run " + model_path("scenarios/free-grm1-case1.xml") + " --duration 1 --out ''",
      "--out must name a directory");
}

// an output that cannot be published is refused before any work, and nothing is left behind
TEST_F(BadInput, OutputsThatCannotBePublished) {
  const std::string free = model_path("scenarios/free-grm1-case1.xml");
  const std::string state = " --state=-3.14159265358979,0,0,7.483,-0.278,4.383";
  const auto folder = dir_ / "folder";
  write("folder/keep.txt", "a user's file");
  write("r1/summary.json/inside", "a directory named like a run file");
  const std::string taken = folder.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + free + " --duration 0.1 -o " + taken, "it is a directory"},
      {"render " + free + " --duration 0.1 -o " + (dir_ / "v.png").string(),
       "not a container for H.264 video"},
      {"render " + free + " --duration 0.1 --snapshot " + taken, "it is a directory"},
      {"stick " + free + " --duration 0.5 -o " + taken, "it is a directory"},
      {"sweep " + free + " --duration 0.1 --vary initial.qvel.0=7:8:2 -o " + taken,
       "it is a directory"},
      {"lyapunov " + model_path("gymnast-grm1.xml") + state + " --duration 1 --history " + taken,
       "it is a directory"},
      {"genmodel --links \"1,0.1,1,0.5;1,0.1,1,0.5\" -o " + taken, "it is a directory"},
      {"run " + free + " --duration 0.1 --out " + taken, "it holds keep.txt"},
      {"run " + free + " --duration 0.1 --out " + (dir_ / "r1").string(), "it holds summary.json"},
      {"run " + free + " --duration 0.1 --out " + (folder / "keep.txt").string(),
       "it is not a directory"},
      // one name for two outputs, or an output on an input
      {"render " + free + " --duration 0.1 -o " + (dir_ / "v.mp4").string() + " --snapshot " +
           (dir_ / "." / "v.mp4").string(),
       "-o and --snapshot name the same file"},
      {"sweep " + free + " --duration 0.1 --vary initial.qvel.0=7:8:2 -o " +
           (dir_ / "s.csv").string() + " --png " + (dir_ / "s.csv").string(),
       "-o and --png name the same file"},
      {"lyapunov " + model_path("gymnast-grm1.xml") + state + " --duration 1 --history " +
           (dir_ / "h.csv").string() + " --png " + (dir_ / "h.csv").string(),
       "--history and --png name the same file"},
      {"sweep " + free + " --duration 0.1 --vary initial.qvel.0=7:8:2 -o " + free,
       "the output would overwrite it"},
      {"convert " + model_path("acrobot.xml") + " -o " + model_path("../models/acrobot.xml"),
       "the output would overwrite it"},
  };
  for (const auto& [args, says] : cases) expect_one_line_error(args, says);
  EXPECT_EQ(slurp(folder / "keep.txt"), "a user's file");
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

// a run folder is replaced only when gymsim wrote all of it: a user's file anywhere in it, down
// in figures/, or a name that merely ends like a temporary, stops the run before any work
TEST_F(BadInput, ARunFolderHoldingAUsersFileIsNotReplaced) {
  const std::string run = "run " + model_path("scenarios/free-grm1-case1.xml") + " --duration 0.1";
  const fs::path out = dir_ / "r";
  Result r = gymsim(run + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  // what gymsim writes there may be replaced: plot's figures and writers' temporaries
  write("r/figures/phase.png", "a figure");
  write("r/figures/inputs.png.host.example.org.4242.0123abcd.partial", "one being written");
  write("r/trajectory.csv.somehost.77.deadbeef.partial", "a run's temporary");
  r = gymsim(run + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "figures")) << "the old figures go with the old run";
  const std::vector<std::pair<std::string, std::string>> users = {
      {"r/figures/notes.txt", "it holds figures/notes.txt"},
      {"r/figures/my-data/table.csv", "it holds figures/my-data"},
      {"r/figures/my-plot.png", "it holds figures/my-plot.png"},
      {"r/thesis.partial", "it holds thesis.partial"},
      {"r/summary.json.partial", "it holds summary.json.partial"},
      {"r/data/table.csv", "it holds data/"},
  };
  for (const auto& [file, says] : users) {
    const fs::path mine = write(file, "a user's file");
    r = gymsim(run + " --out " + out.string());  // (expect_one_line_error: no .partial may exist)
    EXPECT_NE(r.code, 0) << file;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("gymsim: cannot write " + out.string() + ": " + says, 0), 0u) << r.err;
    EXPECT_EQ(slurp(mine), "a user's file") << file;
    const fs::path top = *std::next(fs::path(file).begin());  // the entry of r/ holding it
    fs::remove_all(out / top);
  }
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

// the root of the file system, however written, is refused at once (the path's normalisation
// once looped there for ever)
TEST_F(BadInput, TheRootIsNoRunFolder) {
  std::string up;
  for (int i = 0; i < 40; ++i) up += "../";
  const std::vector<std::string> roots = {"/", "//", "/.", "/./", up, up + ".."};
  for (const std::string& root : roots)
    expect_one_line_error(
        "run " + model_path("scenarios/free-grm1-case1.xml") + " --duration 0.1 --out " + root,
        "it is the root of the file system");
}

// the section is an angle mod 2 pi: one section however it is written, and no level whose
// reduction would lose the angle
TEST_F(BadInput, TheSectionLevelIsAnAngle) {
  const std::string free = model_path("scenarios/free-grm1-case1.xml");
  std::vector<std::string> summaries;
  for (const char* level : {"-3.141592653589793", "3.141592653589793", "9.42477796076938"}) {
    const auto out = dir_ / ("level" + std::string(level));
    const Result r = gymsim("run " + free + " --duration 10 --set section.level=" + level +
                            " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    summaries.push_back(j["revolutions"].dump() + " " + j["sections"].dump() + " " +
                        j["final_state"].dump());
  }
  EXPECT_EQ(summaries[0], summaries[1]);
  EXPECT_EQ(summaries[0], summaries[2]);
  for (const char* level : {"1e10", "1e300", "-1001", "nan", "inf"}) {
    const auto out = dir_ / "refused";
    expect_one_line_error("run " + free + " --duration 1 --set section.level=" +
                              std::string(level) + " --out " + out.string(),
                          "section.level", out);
  }
}

// a design that fails is one line, its candidates in it, whatever each tried (a 1 s horizon
// captures none; the run's own duration plays no part in the design)
TEST_F(BadInput, AFailedAutoDesignIsOneLine) {
  const auto out = dir_ / "run";
  expect_one_line_error(
      "run " + model_path("scenarios/ddfc-grm1-case1.xml") +
          " --set ddfc.design=auto --set ddfc.auto_horizon=1 --duration 1 --out " + out.string(),
      "no candidate design converges (radial 0.8 eps 0.5: from 0.01 off not captured within 1 s",
      out);
}

// no tolerance makes the composite law command a torque MuJoCo would call huge
TEST_F(BadInput, AZeroSingularToleranceGivesNoHugeTorque) {
  const auto out = dir_ / "run";
  const Result r = gymsim("run " + model_path("scenarios/composite-acrobot-singular.xml") +
                          " --duration 1 --set composite.singular_tol=0 --set "
                          "composite.on_singular=saturate --out " +
                          out.string());
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_LE(j["max_abs_u"].get<double>(), 1e9) << r.err;
  EXPECT_EQ(r.err.find("huge value in CTRL"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace gymsim
