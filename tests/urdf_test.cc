// URDF models: a chain written as robotics packages write URDF (no actuators, no geoms) runs as
// MuJoCo translates it, with a motor of gear 1 on q2..qn and a note that says so; `gymsim
// convert` writes the MJCF that ran, which runs the same to the bit; composite control works
// on it with its defaults; its pictures draw stand-in links where it has no geoms.
#include <gtest/gtest.h>

#include <string>

#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/mujoco/urdf.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "tests/support/cli_support.h"
#include "tests/support/png_reader.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::CliTest;

std::string two_link() {
  return (testing::fs::path(__FILE__).parent_path() / "models" / "user-urdf" / "two-link.urdf")
      .string();
}

class Urdf : public CliTest {};

TEST_F(Urdf, RunsWithAMotorOnEachJointButTheFirstAndSaysSo) {
  ASSERT_TRUE(is_urdf(two_link()));
  EXPECT_FALSE(is_urdf(testing::model_path("acrobot.xml")));
  const Scenario sc = load_robot(two_link());
  EXPECT_EQ(sc.chain.n, 2);
  EXPECT_EQ(sc.model->nu, 1);
  EXPECT_EQ(sc.model->actuator_gear[0], 1.0);
  EXPECT_EQ(sc.chain.top_angle, -M_PI);  // it hangs at q = 0
  ASSERT_FALSE(sc.notes.empty());
  EXPECT_NE(sc.notes.front().find("a motor of gear 1 on elbow"), std::string::npos)
      << sc.notes.front();
  // the link the URDF describes: about the pivot, I + m a^2 = 0.083 + 0.25 for each link, and
  // the mass matrix at q = 0 of the straight double pendulum
  const DataPtr d = make_data(sc.model.get());
  mj_forward(sc.model.get(), d.get());
  Eigen::MatrixXd M(2, 2);
  mj_fullM(sc.model.get(), M.data(), d->qM);
  const double i = 0.083, a = 0.5, l = 1, m = 1;
  EXPECT_NEAR(M(0, 0), 2 * i + m * a * a + m * (l * l + a * a + 2 * l * a), 1e-12);
  EXPECT_NEAR(M(1, 1), i + m * a * a, 1e-12);
  EXPECT_NEAR(M(0, 1), i + m * (a * a + l * a), 1e-12);
}

TEST_F(Urdf, ConvertWritesTheMjcfThatRanAndItRunsTheSame) {
  const testing::Result c = gymsim("convert " + two_link() + " -o " + (dir_ / "two.xml").string());
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.err.find("a motor of gear 1 on elbow"), std::string::npos) << c.err;
  const std::vector<std::string> set = {"initial.qpos=-2.5,0.4", "run.duration=5"};
  const RunResult from_urdf = run_scenario(load_scenario(two_link(), set));
  const RunResult from_mjcf = run_scenario(load_scenario((dir_ / "two.xml").string(), set));
  EXPECT_EQ(from_urdf.final_state, from_mjcf.final_state);
  EXPECT_EQ(from_urdf.steps, from_mjcf.steps);
  expect_one_line_error(
      "convert " + (dir_ / "none.urdf").string() + " -o " + (dir_ / "x.xml").string(), "cannot",
      dir_ / "x.xml");
}

TEST_F(Urdf, CompositeControlStandsItUpWithItsDefaults) {
  const RunResult r = run_scenario(load_scenario(
      two_link(), {"controller=composite", "initial.qpos=-3.0,0.1", "run.duration=40"}));
  ASSERT_EQ(r.status, RunStatus::ok) << r.message;
  EXPECT_TRUE(r.converged);
  EXPECT_NEAR(std::remainder(r.final_state[0] + M_PI, 2 * M_PI), 0, 1e-5);
  EXPECT_NEAR(r.final_state[1], 0, 1e-5);
}

// without geoms the links are drawn as capsules from joint to joint (else the picture is empty)
TEST_F(Urdf, APictureOfAModelWithoutGeomsDrawsItsLinks) {
  const std::string png = (dir_ / "stick.png").string();
  const testing::Result r = gymsim("stick " + two_link() +
                                   " --set initial.qpos=-3.0,0.1 --set initial.qvel=9,0 "
                                   "--duration 5 --size 320x180 -o " +
                                   png);
  ASSERT_EQ(r.code, 0) << r.err;
  const testing::RgbImage image = testing::read_png(png);
  const unsigned char* corner = image.rgb.data();  // the background
  long drawn = 0;
  for (size_t p = 0; p + 2 < image.rgb.size(); p += 3) {
    drawn += std::abs(image.rgb[p] - corner[0]) + std::abs(image.rgb[p + 1] - corner[1]) > 60;
  }
  std::printf("%ld of %d pixels drawn\n", drawn, image.width * image.height);
  EXPECT_GT(drawn, 500);
}

}  // namespace
}  // namespace gymsim
