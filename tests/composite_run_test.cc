// Composite control in closed-loop runs (zero-order hold at 1 kHz): every shipped scenario
// meets its own success criterion, the Acrobot of Fig. 7 for each Theta, the 4-link chain
// from 0.1 rad off upright with both centre joints, the step-like targets of Fig. 12, the
// gymnast's handstand, and the singular start of Fig. 6 gives its documented answer.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "plugins/scenario/scenario_run.h"
#include "tests/support/pins.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

struct Outcome {
  RunResult r;
  double err = 0;  // max(|q - q*| mod 2 pi, |qd|) at the end, q* the final target
};

Outcome run(const char* file, std::vector<std::string> set = {}) {
  const Scenario sc = load_scenario(model_path(file), set);
  Outcome o;
  o.r = run_scenario(sc);
  const int n = sc.chain.n;
  const auto& target = o.r.controller["targets"].back()["q"];
  for (int i = 0; i < n; ++i) {
    o.err = std::max(
        o.err, std::abs(std::remainder(o.r.final_state[i] - target[i].get<double>(), 2 * M_PI)));
    o.err = std::max(o.err, std::abs(o.r.final_state[n + i]));
  }
  return o;
}

double settle(const RunResult& r, const char* which, size_t target = 0) {
  const auto& v = r.controller["targets"][target][which];
  return v.is_null() ? INFINITY : v.get<double>();
}

// docs/composite.md's table of these runs (the page is where they are written; each test here
// checks its rows): the cell of `row` under `column`, to its digits
void expect_row(const std::string& row, const char* column, const std::vector<double>& computed) {
  testing::expect_table_cell("docs/composite.md", row, column, computed);
}

TEST(CompositeRun, AcrobotFig7ConvergesForEachTheta) {
  // paper 2, Fig. 7: K = (200, 6, 12, 8), Theta in {2.8, 3.0, 3.2}, from (0.4, 2.0) and
  // (0.3, 1.5); 90 s at 1 kHz (the paper's figure shows 60 s)
  for (const char* start : {"initial.qpos=0.4,2.0", "initial.qpos=0.3,1.5"}) {
    std::vector<double> t2, t6, u;  // per Theta
    for (double theta : {2.8, 3.0, 3.2}) {
      const Outcome o = run("scenarios/composite-acrobot.xml",
                            {start, fmt::format("composite.theta={}", theta), "run.duration=90"});
      std::printf(
          "Acrobot %s, Theta %.1f: |q|,|qd| < 1e-2 from %.2f s, < 1e-6 from %.2f s, at 90 s %.2g, "
          "max |u| %.1f N m, min |h_c|/scale %.3f\n",
          start, theta, settle(o.r, "settle_time_1e-2"), settle(o.r, "settle_time_1e-6"), o.err,
          o.r.max_abs_u, o.r.controller["min_h_ratio"].get<double>());
      EXPECT_EQ(o.r.status, RunStatus::ok);
      EXPECT_TRUE(o.r.converged);  // the law's own criterion: 1e-2 at the end
      EXPECT_FALSE(o.r.controller["singular"].get<bool>());
      EXPECT_LT(settle(o.r, "settle_time_1e-2"), 30);
      // the p loop is the slow one: its pole is -0.415, -0.305, -0.237 /s for Theta = 2.8,
      // 3.0, 3.2, so Theta = 3.2 misses 1e-6 at 60 s, the length of the paper's figure
      EXPECT_EQ(settle(o.r, "settle_time_1e-6") < 60, theta < 3.1) << theta;
      EXPECT_LT(o.err, 1e-6);
      EXPECT_LT(o.r.max_abs_u, 200);
      t2.push_back(settle(o.r, "settle_time_1e-2"));
      t6.push_back(settle(o.r, "settle_time_1e-6"));
      u.push_back(o.r.max_abs_u);
      if (std::string(start) == "initial.qpos=0.4,2.0") {
        const std::string row = fmt::format("Acrobot, Θ = {:.1f}", theta);
        expect_row(row, "1e-2 from", {t2.back()});
        expect_row(row, "1e-6 from", {t6.back()});
        expect_row(row, "max \\|u\\|", {u.back()});
      }
      if (std::string(start) == "initial.qpos=0.4,2.0" && theta == 3.0) {
        // the shipped scenario's run, as the README states it (docs/figures.md)
        testing::expect_figure("acrobot.time", {t2.back()});
        testing::expect_figure("acrobot.max_u", {u.back()});
      }
      if (std::string(start) == "initial.qpos=0.4,2.0" && theta == 3.2)
        testing::expect_figure("acrobot.theta32.time_1e6", {t6.back()});
    }
    if (std::string(start) == "initial.qpos=0.3,1.5") {
      const std::string row = "Acrobot, Θ = 2.8 / 3.0 / 3.2";
      expect_row(row, "1e-2 from", t2);
      expect_row(row, "1e-6 from", t6);
      expect_row(row, "max \\|u\\|", u);
    }
  }
}

TEST(CompositeRun, Chain4ShippedScenariosConverge) {
  for (const char* file :
       {"scenarios/composite-chain4.xml", "scenarios/composite-chain4-hip.xml"}) {
    const Outcome o = run(file);
    std::printf("%s: 1e-2 from %.2f s, 1e-6 from %.2f s, max |u| %.2f N m\n", file,
                settle(o.r, "settle_time_1e-2"), settle(o.r, "settle_time_1e-6"), o.r.max_abs_u);
    EXPECT_EQ(o.r.status, RunStatus::ok) << file;
    EXPECT_TRUE(o.r.converged) << file;
    // the property is convergence; the limit is a pin (tests/support/pins.h)
    EXPECT_LT(settle(o.r, "settle_time_1e-6"), testing::pins::kChain4Settle) << file;
    const bool first = std::string(file) == "scenarios/composite-chain4.xml";
    const std::string row = first ? "chain4, centre q2" : "chain4, centre q3 (hip)";
    expect_row(row, "1e-2 from", {settle(o.r, "settle_time_1e-2")});
    expect_row(row, "1e-6 from", {settle(o.r, "settle_time_1e-6")});
    expect_row(row, "max \\|u\\|", {o.r.max_abs_u});
    // the figures the docs state in more than one place (docs/figures.md)
    if (first)
      testing::expect_figure("chain4.time", {settle(o.r, "settle_time_1e-2")});
    else
      testing::expect_figure("chain4_hip.max_u", {o.r.max_abs_u});
  }
}

// 0.1 rad off upright in every joint, all 16 sign patterns, both centre joints. The hip
// (q3) converges from all of them. The first joint (q2) converges where the fast phase's
// excursion is small and stops at a flagged singular point (never NaN) where it is not:
// at fixed p the balanced posture is q2 ~ 12.8 p + 3.1 q3 + 0.75 q4 (linearised), about
// 2.5 rad away from the curled start, and the way there crosses h_c = 0 (docs/composite.md).
TEST(CompositeRun, Chain4FromPointOneOffInEveryJoint) {
  int converged_q2 = 0;
  for (int pattern = 0; pattern < 16; ++pattern) {
    double q[4];
    for (int i = 0; i < 4; ++i) q[i] = (pattern >> (3 - i) & 1) ? -0.1 : 0.1;
    const std::string start = fmt::format("initial.qpos={},{},{},{}", q[0], q[1], q[2], q[3]);
    const Outcome hip = run("scenarios/composite-chain4-hip.xml", {start});
    EXPECT_TRUE(hip.r.converged) << start;
    EXPECT_LT(hip.err, 1e-4) << start;
    const Outcome first = run("scenarios/composite-chain4.xml", {start});
    const bool singular = first.r.controller["singular"].get<bool>();
    std::printf("%s: hip 1e-2 from %.1f s (max |u| %.1f); q2 %s (max |u| %.1f)\n", start.c_str(),
                settle(hip.r, "settle_time_1e-2"), hip.r.max_abs_u,
                first.r.converged
                    ? fmt::format("1e-2 from {:.1f} s", settle(first.r, "settle_time_1e-2")).c_str()
                    : fmt::format("stopped: {}", first.r.message.substr(0, 60)).c_str(),
                first.r.max_abs_u);
    EXPECT_TRUE(first.r.final_state.allFinite()) << start;
    EXPECT_TRUE(first.r.converged || (first.r.status == RunStatus::stopped && singular)) << start;
    // the expected outcome: q1 and q2 of opposite signs, and not (+, -, +, +) or its mirror
    const bool expect = q[0] * q[1] < 0 && !(q[2] * q[0] > 0 && q[3] * q[0] > 0);
    EXPECT_EQ(first.r.converged, expect) << start;
    converged_q2 += first.r.converged ? 1 : 0;
  }
  // a pin (tests/support/pins.h); the expectation above says which six and why
  EXPECT_EQ(converged_q2, testing::pins::kChain4FirstJointConverged);
}

TEST(CompositeRun, StepLikeTargetsAreEachReachedWithinTheirHold) {
  const Outcome o = run("scenarios/composite-chain4-steps.xml");
  ASSERT_EQ(o.r.controller["targets"].size(), 3u);
  EXPECT_EQ(o.r.status, RunStatus::ok);
  EXPECT_TRUE(o.r.converged);
  std::vector<double> after;  // each target's time within 1e-2 after its switch
  for (size_t i = 0; i < 3; ++i) {
    const auto& t = o.r.controller["targets"][i];
    const double from = t["from"].get<double>();
    std::printf("target %zu from %.0f s: within 1e-2 after %.2f s, max |u| %.2f N m\n", i, from,
                settle(o.r, "settle_time_1e-2", i) - from, t["max_abs_u"].get<double>());
    // the step grid's time (30000 steps of 1 ms summed per 30 s: measured 4.9e-11 off 30 i s)
    EXPECT_NEAR(from, 30.0 * static_cast<double>(i), 1e-9);
    // within the 30 s hold (the property), and within a pin of it (tests/support/pins.h)
    EXPECT_LT(settle(o.r, "settle_time_1e-2", i) - from, testing::pins::kStepLikeSettle) << i;
    after.push_back(settle(o.r, "settle_time_1e-2", i) - from);
  }
  expect_row("chain4 steps, hip", "1e-2 from", after);
  expect_row("chain4 steps, hip", "max \\|u\\|", {o.r.max_abs_u});
}

TEST(CompositeRun, GymnastHandstandIsCaughtFromEitherSide) {
  for (const char* start :
       {"initial.qpos=-3.041592653589793,0.1,0.1", "initial.qpos=3.041592653589793,-0.1,-0.1",
        "initial.qpos=-3.091592653589793,0.05,-0.05"}) {
    const Outcome o = run("scenarios/composite-gymnast-handstand.xml", {start});
    std::printf("GRM-I %s: 1e-2 from %.2f s, 1e-6 from %.2f s, q1 at the end %.6f, max |u| %.1f\n",
                start, settle(o.r, "settle_time_1e-2"), settle(o.r, "settle_time_1e-6"),
                o.r.final_state[0], o.r.max_abs_u);
    EXPECT_TRUE(o.r.converged) << start;
    // at 1e-6 by the end, the criterion of docs/composite.md's "1e-6 from" (measured 2e-11
    // at the end of the run: the loop keeps contracting; a bound on it would be a pin)
    EXPECT_LT(o.err, 1e-6) << start;
    EXPECT_NEAR(std::abs(o.r.final_state[0]), M_PI, 1e-6) << start;  // the handstand
    EXPECT_LE(o.r.max_abs_u, 300 + 1e-9);
    if (std::string(start) == "initial.qpos=-3.041592653589793,0.1,0.1") {
      const char* row = "GRM-I handstand, hip, Θ = 2.5, 300 N m limit";
      expect_row(row, "1e-2 from", {settle(o.r, "settle_time_1e-2")});
      expect_row(row, "1e-6 from", {settle(o.r, "settle_time_1e-6")});
      expect_row(row, "max \\|u\\|", {o.r.max_abs_u});
    }
  }
}

TEST(CompositeRun, SingularStartStopsWithAClearAnswer) {
  // Fig. 6's start: alpha = 0 exactly (both links horizontal); on_singular = stop
  const Outcome o = run("scenarios/composite-acrobot-singular.xml");
  EXPECT_EQ(o.r.status, RunStatus::stopped);
  EXPECT_NE(o.r.message.find("singular"), std::string::npos) << o.r.message;
  EXPECT_FALSE(o.r.converged);
  const nlohmann::json& c = o.r.controller;
  EXPECT_TRUE(c["singular"].get<bool>());
  EXPECT_EQ(c["singular_time"].get<double>(), 0.0);
  EXPECT_NEAR(c["singular_state"][0].get<double>(), M_PI / 2, 1e-15);
  EXPECT_LT(c["singular_h_ratio"].get<double>(), 1e-15);  // zero up to cos(pi/2) rounding
  EXPECT_EQ(o.r.max_abs_u, 0);
  EXPECT_TRUE(o.r.final_state.allFinite());
}

TEST(CompositeRun, SingularStartWithSaturationIsFiniteAndRecovers) {
  // on_singular = saturate: |h_c| is bounded below by singular_tol h_scale and the torque by
  // u_max. With 20 N m the Acrobot falls off the singular point, turns once about the pivot
  // and is caught upright (q1 = 2 pi); without a limit one 1 ms kick of ~2e5 N m does it.
  for (const char* limit : {"composite.u_max=20", "composite.u_max=0"}) {
    const Outcome o =
        run("scenarios/composite-acrobot-singular.xml", {"composite.on_singular=saturate", limit});
    std::printf(
        "saturate, %s: status %s, singular steps %ld, max |u| %.4g, q at the end (%.6f, "
        "%.6f), 1e-2 from %.2f s\n",
        limit, to_string(o.r.status), o.r.controller["singular_steps"].get<long>(), o.r.max_abs_u,
        o.r.final_state[0], o.r.final_state[1], settle(o.r, "settle_time_1e-2"));
    EXPECT_EQ(o.r.status, RunStatus::ok) << limit;
    EXPECT_TRUE(o.r.final_state.allFinite()) << limit;
    EXPECT_TRUE(o.r.controller["singular"].get<bool>()) << limit;
    EXPECT_TRUE(o.r.converged) << limit;
  }
}

TEST(CompositeRun, SummaryAndCommandLine) {
  namespace fs = std::filesystem;
  const testing::TempDir temp;
  const fs::path dir = temp.path();
  auto gymsim = [&](const std::string& args, std::string& out) {
    const fs::path file = dir / "stdout";
    const std::string cmd = std::string(GYMSIM_EXE) + " " + args + " >" + file.string() + " 2>" +
                            (dir / "stderr").string();
    const int status = std::system(cmd.c_str());
    std::ifstream f(file);
    std::stringstream s;
    s << f.rdbuf();
    out = s.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  ASSERT_EQ(gymsim("run " + model_path("scenarios/composite-acrobot.xml") +
                       " --duration 30 --set composite.theta=2.8 --out " + (dir / "a").string(),
                   out),
            0);
  nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["controller"], "composite");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_EQ(j["final_state"].size(), 4u);
  EXPECT_GT(j["max_abs_u"].get<double>(), 0);
  for (const char* key : {"singular", "max_abs_u", "targets", "theta", "k", "center_joint"})
    EXPECT_TRUE(j["controller_summary"].contains(key)) << key;
  EXPECT_EQ(j["controller_summary"]["theta"], 2.8);
  // the singular start: exit status 3, the answer in the summary
  EXPECT_EQ(gymsim("run " + model_path("scenarios/composite-acrobot-singular.xml") + " --out " +
                       (dir / "s").string(),
                   out),
            3);
  j = nlohmann::json::parse(out);
  EXPECT_EQ(j["status"], "stopped");
  EXPECT_TRUE(j["controller_summary"]["singular"].get<bool>());
  EXPECT_EQ(j["controller_summary"]["singular_state"].size(), 4u);
}

}  // namespace
}  // namespace gymsim
