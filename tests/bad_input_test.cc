// Bad input, table-driven: each case is a command line, what its one stderr line must say, and
// the output that must not appear. Each must exit non-zero with exactly one line.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::CliTest;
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

}  // namespace
}  // namespace gymsim
