// Results that must not move when the code is reorganised: a DDFC run, a composite-control run
// and a render's end state, against the pins of tests/support/pins.h (where the values came from
// and why kEndStateTol is what it is).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "plugins/render/recorder.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/pins.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

using namespace testing::pins;
constexpr double kTol = kEndStateTol;

template <std::size_t N>
Eigen::VectorXd vec(const std::array<double, N>& a) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), Eigen::Index(N));
}

double largest_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size()) return INFINITY;
  return (a - b).cwiseAbs().maxCoeff();
}

// gymsim run models/scenarios/ddfc-grm2.xml --duration 30
TEST(Regression, DdfcRunEndsWhereItDidBefore) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=30"});
  const RunResult r = run_scenario(sc);
  const Eigen::VectorXd final_state = vec(kDdfcGrm2FinalState);
  const Eigen::VectorXd fixed_point = vec(kDdfcGrm2FixedPoint);
  const double d = std::max(largest_difference(r.final_state, final_state),
                            largest_difference(r.fixed_point, fixed_point));
  std::printf("DDFC, GRM-II, 30 s: largest difference %.3g\n", d);
  EXPECT_LT(d, kTol);
  EXPECT_EQ(r.sections, kDdfcGrm2Sections);
  EXPECT_NEAR(r.step_norm, kDdfcGrm2StepNorm, kTol);
  EXPECT_NEAR(r.max_abs_u, kDdfcGrm2MaxAbsU, kTol * kDdfcGrm2MaxAbsU);
  EXPECT_EQ(r.split_steps, kDdfcGrm2Pulses);  // one per pulse: the crossings where the law acted
  EXPECT_EQ(r.controller["active_sections"], kDdfcGrm2Pulses);
  EXPECT_NEAR(r.controller["first_active_time"].get<double>(), kDdfcGrm2FirstActiveTime, kTol);
}

// gymsim run models/scenarios/composite-chain4-hip.xml --duration 20
TEST(Regression, CompositeRunEndsWhereItDidBefore) {
  const Scenario sc =
      load_scenario(model_path("scenarios/composite-chain4-hip.xml"), {"run.duration=20"});
  const RunResult r = run_scenario(sc);
  const Eigen::VectorXd final_state = vec(kCompositeChain4HipFinalState);
  const double d = largest_difference(r.final_state, final_state);
  std::printf("composite, chain4 hip, 20 s: largest difference %.3g\n", d);
  EXPECT_LT(d, kTol);
  EXPECT_NEAR(r.max_abs_u, kCompositeChain4HipMaxAbsU, kTol * kCompositeChain4HipMaxAbsU);
  EXPECT_NEAR(r.controller["min_h_ratio"].get<double>(), kCompositeChain4HipMinHRatio, kTol);
  EXPECT_FALSE(r.singular);
}

// gymsim render models/scenarios/ddfc-grm2.xml --duration 12 --from 11.5 --size 320x240 -o X.mp4
TEST(Regression, RenderEndsWhereItDidBefore) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=12"});
  RecordSettings s;
  s.duration = 12;
  s.from = 11.5;
  s.render.width = 320;
  s.render.height = 240;
  const testing::TempDir dir;
  s.video = (dir / "grm2.mp4").string();
  Controller controller = make_controller(sc);
  const RecordResult r = record(sc, controller, s);
  const Eigen::VectorXd final_state = vec(kRenderGrm2FinalState);
  const double d = largest_difference(r.final_state, final_state);
  std::printf("render, GRM-II, 12 s: largest difference %.3g, %ld frames\n", d, r.frames);
  EXPECT_LT(d, kTol);
  EXPECT_EQ(r.sections, kRenderGrm2Sections);
  EXPECT_EQ(r.frames, kRenderGrm2Frames);
}

}  // namespace
}  // namespace gymsim
