// Results that must not move when the code is reorganised: a DDFC run, a composite-control run
// and a render's end state, against the values `gymsim` printed before plugins/ was split by
// concern (commit 65d1259; the commands are in each test's comment). The DDFC runs' values were
// taken again when a crossing stopped splitting its step unless a pulse starts there (issue 25:
// the free motion before the law acts is now a plain mj_step loop's, and each crossing is
// located in reduced turns): they moved by 3e-6, the DDFC scenarios' convergence times by
// < 2e-6 s.
//
// Tolerance: on the machine the values were recorded on, the runs agree to the bit (each test
// prints the largest difference). Elsewhere glibc may choose other code paths for sin, cos and
// exp (its FMA variants), whose last bits can differ; over these runs (30 s at most, the law
// contracting or the free motion's exponents ~0.01 /s) a 1e-16 difference stays far below
// 1e-9, while any change of the physics, the step grid or a law moves these numbers by far
// more than that.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>

#include "plugins/render/recorder.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;
using testing::vec;

constexpr double kTol = 1e-9;

double largest_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size()) return INFINITY;
  return (a - b).cwiseAbs().maxCoeff();
}

// gymsim run models/scenarios/ddfc-grm2.xml --duration 30
TEST(Regression, DdfcRunEndsWhereItDidBefore) {
  const Scenario sc = load_scenario(model_path("scenarios/ddfc-grm2.xml"), {"run.duration=30"});
  const RunResult r = run_scenario(sc);
  const Eigen::VectorXd final_state =
      vec({0.5083635149629337, -0.27156021791989504, 0.5172091819215638, 9.092757417622021,
           1.5467244989134474, 0.44632618705900745});
  const Eigen::VectorXd fixed_point =
      vec({-3.141592653589793, 0.273172203621028, -0.2228839935615291, 5.417851069994531,
           7.14796505712821, -6.077770235572041});
  const double d = std::max(largest_difference(r.final_state, final_state),
                            largest_difference(r.fixed_point, fixed_point));
  std::printf("DDFC, GRM-II, 30 s: largest difference %.3g\n", d);
  EXPECT_LT(d, kTol);
  EXPECT_EQ(r.sections, 42);
  EXPECT_NEAR(r.step_norm, 3.7180484078957914, kTol);
  EXPECT_NEAR(r.max_abs_u, 445.4858947735478, kTol * 445);
  EXPECT_EQ(r.split_steps, 25);  // one per pulse: the crossings where the law acted
  EXPECT_EQ(r.controller["active_sections"], 25);
  EXPECT_NEAR(r.controller["first_active_time"].get<double>(), 2.802098209802946, kTol);
}

// gymsim run models/scenarios/composite-chain4-hip.xml --duration 20
TEST(Regression, CompositeRunEndsWhereItDidBefore) {
  const Scenario sc =
      load_scenario(model_path("scenarios/composite-chain4-hip.xml"), {"run.duration=20"});
  const RunResult r = run_scenario(sc);
  const Eigen::VectorXd final_state =
      vec({-0.004131624990715056, 0.00011961256700975296, 0.016242288175507255,
           0.00020237526188994712, 0.0010323798083161535, -2.975281535854805e-05,
           -0.004059008419553649, -5.040241464317782e-05});
  const double d = largest_difference(r.final_state, final_state);
  std::printf("composite, chain4 hip, 20 s: largest difference %.3g\n", d);
  EXPECT_LT(d, kTol);
  EXPECT_NEAR(r.max_abs_u, 48.46099706847867, kTol * 48);
  EXPECT_NEAR(r.controller["min_h_ratio"].get<double>(), 0.03125080390243777, kTol);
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
  const Eigen::VectorXd final_state =
      vec({-2.93665737163139, -0.2091956280460745, 0.36901480469168674, 6.062705581011961,
           5.322967040159242, -4.111870851237176});
  const double d = largest_difference(r.final_state, final_state);
  std::printf("render, GRM-II, 12 s: largest difference %.3g, %ld frames\n", d, r.frames);
  EXPECT_LT(d, kTol);
  EXPECT_EQ(r.sections, 17);
  EXPECT_EQ(r.frames, 30);
}

}  // namespace
}  // namespace gymsim
