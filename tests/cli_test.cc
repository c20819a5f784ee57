// The command line's contract: results as JSON and files, and for bad input one
// line on stderr, a non-zero exit and no file that looks finished.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

namespace fs = std::filesystem;
using testing::model_path;

using Cli = testing::CliTest;
using testing::Result;
using testing::slurp;

TEST_F(Cli, RunWritesTrajectorySectionsAndSummary) {
  const fs::path out = dir_ / "run";
  const Result r = gymsim("run " + model_path("scenarios/free-grm1-case1.xml") +
                          " --duration 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  for (const char* key : {"scenario", "controller", "duration", "sections", "converged",
                          "fixed_point", "step_norm", "max_abs_u", "wall_seconds"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["scenario"], "free-grm1-case1");
  EXPECT_EQ(summary["controller"], "none");
  EXPECT_DOUBLE_EQ(summary["duration"].get<double>(), 3.0);
  EXPECT_EQ(summary["sections"], 4);  // T = 0.700 s
  EXPECT_EQ(summary["fixed_point"].size(), 6u);
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "summary.json")), summary);

  // sections.csv: header and one row per crossing, each on the section
  std::istringstream sections(slurp(out / "sections.csv"));
  std::string line;
  std::getline(sections, line);
  EXPECT_EQ(line, "k,t,q1,q2,q3,qd1,qd2,qd3,u2,u3,step_norm,active,saturated");
  int rows = 0;
  while (std::getline(sections, line)) {
    ++rows;
    const double q1 = std::stod(line.substr(line.find(',', line.find(',') + 1) + 1));
    EXPECT_NEAR(q1, -M_PI, 1e-12);
  }
  EXPECT_EQ(rows, 4);
  // trajectory.csv: 5 ms samples from 0 to 3 s
  std::istringstream traj(slurp(out / "trajectory.csv"));
  int samples = -1;
  while (std::getline(traj, line)) ++samples;
  EXPECT_NEAR(samples, 601 + 4, 5);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_NE(e.path().extension(), ".partial") << e.path();
}

TEST_F(Cli, SetOverridesTheScenario) {
  const fs::path out = dir_ / "run";
  const Result r = gymsim(
      "run " + model_path("scenarios/free-grm1-case1.xml") +
      " --duration 1 --set initial.qvel.0=7.0 --set=initial.qpos=-3.141592653589793,0.1,0 --out " +
      out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out)["settings"];
  EXPECT_DOUBLE_EQ(s["initial.qvel"][0].get<double>(), 7.0);
  EXPECT_DOUBLE_EQ(s["initial.qvel"][1].get<double>(), -0.278);
  EXPECT_DOUBLE_EQ(s["initial.qpos"][1].get<double>(), 0.1);
}

TEST_F(Cli, ShootPrintsTheOrbit) {
  const Result r =
      gymsim("shoot " + model_path("gymnast-grm1.xml") + " --qd1 7.483 --guess=-0.3,4.4");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["x0"].size(), 6u);
  EXPECT_NEAR(j["x0"][4].get<double>(), -0.278, 5e-4);
  EXPECT_LT(j["residual"].get<double>(), 1e-6);
  EXPECT_NEAR(j["period"].get<double>(), 0.700, 1e-3);
}

TEST_F(Cli, LinearizePrintsJacobiansAndEigenvalues) {
  const std::string x =
      "--state=-3.141592653589793,0,0,7.483,-0.2782233231022236,4.383192015319024";
  const Result r =
      gymsim("linearize " + model_path("gymnast-grm1.xml") + " " + x + " --variational");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["A"].size(), 5u);
  EXPECT_EQ(j["A"][0].size(), 5u);
  EXPECT_EQ(j["B"].size(), 5u);
  EXPECT_EQ(j["B"][0].size(), 2u);
  EXPECT_EQ(j["eigenvalues"].size(), 5u);
  EXPECT_LT(j["relative_difference"].get<double>(), 1e-6);
  const Result full =
      gymsim("linearize " + model_path("gymnast-grm1.xml") + " " + x + " --full --tau 0.01");
  ASSERT_EQ(full.code, 0) << full.err;
  EXPECT_EQ(nlohmann::json::parse(full.out)["A"].size(), 6u);
}

TEST_F(Cli, SweepAndLyapunovDrawTheirFigures) {
  auto is_png = [](const fs::path& p) { return slurp(p).rfind("\x89PNG\r\n\x1a\n", 0) == 0; };
  const Result sweep =
      gymsim("sweep " + model_path("scenarios/free-grm1-case1.xml") +
             " --vary initial.qvel.0=7:8:2 --vary initial.qvel.2=4.3:4.4:2 --duration 2 -o " +
             (dir_ / "s.csv").string() + " --png " + (dir_ / "basin.png").string());
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  EXPECT_EQ(nlohmann::json::parse(sweep.out)["runs"], 4);
  EXPECT_TRUE(is_png(dir_ / "basin.png"));
  const Result lyap =
      gymsim("lyapunov " + model_path("gymnast-grm1.xml") +
             " --state=-3.141592653589793,0.1,0.2,6.683,0.222,3.183 --duration 2 --history " +
             (dir_ / "h.csv").string() + " --png " + (dir_ / "lyap.png").string());
  ASSERT_EQ(lyap.code, 0) << lyap.err;
  const auto j = nlohmann::json::parse(lyap.out);
  EXPECT_EQ(j["per"], "second");
  EXPECT_EQ(j["spectrum"].size(), 6u);
  EXPECT_TRUE(is_png(dir_ / "lyap.png"));
  expect_one_line_error("sweep " + model_path("scenarios/free-grm1-case1.xml") + " --vary x=1 -o " +
                            (dir_ / "t.csv").string(),
                        "NAME=LO:HI:N");
  expect_one_line_error("sweep " + model_path("scenarios/free-grm1-case1.xml") +
                            " --vary x=1:2 -o " + (dir_ / "t.csv").string(),
                        "needs --samples");
  expect_one_line_error("lyapunov " + model_path("gymnast-grm1.xml") + " --state=1,2 --duration 1",
                        "needs 6 values");
}

TEST_F(Cli, DivergedRunSaysSoInTheSummary) {
  const fs::path out = dir_ / "run";
  // a torque of 1e8 N m at t = 0 (docs/composite.md, singular points)
  const Result r = gymsim("run " + model_path("scenarios/composite-acrobot-singular.xml") +
                          " --duration 1 --set composite.singular_tol=0 --set "
                          "composite.on_singular=saturate --out " +
                          out.string());
  EXPECT_EQ(r.code, 3);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_FALSE(j["message"].get<std::string>().empty());
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "summary.json"))["status"], "diverged");
}

TEST_F(Cli, BadFilesAreOneLineErrors) {
  const std::string scenario = model_path("scenarios/free-grm1-case1.xml");
  expect_one_line_error("run " + (dir_ / "missing.xml").string(), "no such file");
  expect_one_line_error("run " + write("broken.xml", "<mujoco><worldbody><body></mujoco>").string(),
                        "cannot load");
  expect_one_line_error("shoot " + (dir_ / "missing.xml").string() + " --qd1 7", "no such file");
  // not a planar chain of hinges with a passive first joint
  expect_one_line_error(
      "run " + write("slide.xml",
                     "<mujoco><worldbody><body><joint type='slide'/><geom size='.1'/>"
                     "<body><joint/><geom size='.1'/></body></body></worldbody>"
                     "<actuator><motor joint='unnamed'/></actuator></mujoco>")
                   .string(),
      "not");
  expect_one_line_error(
      "run " + write("free.xml",
                     "<mujoco><worldbody><body><freejoint/><geom size='.1'/></body>"
                     "</worldbody></mujoco>")
                   .string(),
      "not a planar chain");
  expect_one_line_error(
      "run " + write("actuated.xml",
                     "<mujoco><worldbody><body><joint name='a' axis='0 1 0'/><geom size='.1'/>"
                     "<body><joint name='b' axis='0 1 0'/><geom size='.1'/></body></body>"
                     "</worldbody><actuator><motor joint='a'/></actuator></mujoco>")
                   .string(),
      "passive");
  expect_one_line_error(
      "run " + write("skew.xml",
                     "<mujoco><worldbody><body><joint name='a' axis='0 1 0'/><geom size='.1'/>"
                     "<body><joint name='b' axis='1 0 0'/><geom size='.1'/></body></body>"
                     "</worldbody><actuator><motor joint='b'/></actuator></mujoco>")
                   .string(),
      "axis");
  expect_one_line_error("run " + scenario + " --out /proc/gymsim/forbidden", "cannot");
}

TEST_F(Cli, BadParametersAreOneLineErrors) {
  const std::string run =
      "run " + model_path("scenarios/free-grm1-case1.xml") + " --out " + (dir_ / "r").string();
  expect_one_line_error(run + " --set no.such=1", "parameter no.such is unknown");
  expect_one_line_error(run + " --set initial.qpos=1,2", "needs 3 value(s)");
  expect_one_line_error(run + " --set initial.qvel.0=nan", "not a finite number");
  expect_one_line_error(run + " --set initial.qvel.7=1", "out of range");
  expect_one_line_error(run + " --set run.duration", "name=value");
  expect_one_line_error(run + " --set run.duration=-1", "outside");
  expect_one_line_error(run + " --set section.direction=0.5", "whole number");
  expect_one_line_error(run + " --set controller=pid", "not one of");
  expect_one_line_error(run + " --duration nan", "duration");
  // a scenario with an unknown custom entry
  // (MuJoCo resolves includes relative to the including file)
  const std::string robot = fs::relative(model_path("gymnast-grm1.xml"), dir_).string();
  const fs::path bad = write(
      "bad-scenario.xml", "<mujoco><include file='" + robot +
                              "'/><custom><numeric name='ddfc.mew' data='1'/></custom></mujoco>");
  expect_one_line_error("run " + bad.string(), "parameter ddfc.mew (in ");
  EXPECT_FALSE(fs::exists(dir_ / "r" / "summary.json"));
}

TEST_F(Cli, BadShootAndGenmodelInputAreOneLineErrors) {
  const std::string grm1 = model_path("gymnast-grm1.xml");
  expect_one_line_error("shoot " + grm1 + " --qd1 nan", "qd1");
  expect_one_line_error("shoot " + grm1 + " --qd1 7.483 --guess 1", "--guess needs 2 values");
  expect_one_line_error("shoot " + grm1 + " --qd1 7.483 --guess=1,x", "not a number");
  expect_one_line_error("linearize " + grm1 + " --state=-3.14159,0,0,7.483", "needs 6 values");
  expect_one_line_error("linearize " + grm1 + " --state=-3.0,0,0,7.483,-0.278,4.383",
                        "not on the section");
  expect_one_line_error("linearize " + grm1 + " --state=-3.141592653589793,0,0,nan,-0.278,4.383",
                        "not a finite number");
  expect_one_line_error(
      "linearize " + grm1 + " --state=-3.141592653589793,0,0,7.483,-0.278,4.383 --tau -1", "tau");
  const std::string out = (dir_ / "robot.xml").string();
  expect_one_line_error("genmodel --links '1,0,1' -o " + out, "expected 4 numbers");
  expect_one_line_error("genmodel --links '1,0,1,0.5' -o " + out, "fewer than 2 links");
  expect_one_line_error("genmodel --links '-1,0,1,0.5;1,0,1,0.5' -o " + out, "mass");
  expect_one_line_error("genmodel --links '1,0,1,2;1,0,1,0.5' -o " + out, "[0, l]");
  expect_one_line_error("genmodel --links '1,0,1,0.5;1,0,1,0.5' --convention upside -o " + out,
                        "convention");
  expect_one_line_error("genmodel --links '1,0,1,0.5;1,0,1,0.5' -o /proc/nowhere/robot.xml",
                        "cannot write");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
  expect_one_line_error("frobnicate", "subcommand");
}

TEST_F(Cli, GenmodelWritesALoadableChain) {
  const std::string out = (dir_ / "robot.xml").string();
  const Result r = gymsim(
      "genmodel --links '2,0.1,1,0.5;1,0.05,0.8,0.4;1,0.05,0.8,0.4' --convention chain -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const Result run = gymsim("run " + out + " --duration 0.5 --out " + (dir_ / "r").string());
  EXPECT_EQ(run.code, 0) << run.err;
}

}  // namespace
}  // namespace gymsim
