// Which orbit `shoot` returns when a qd1 has several (issue 24): the straight-body giant swing,
// the least relative joint motion, with the others listed; and the one-line error that names the
// nearest qd1 with an orbit where there is none.
#include <gtest/gtest.h>

#include <cstdio>

#include <fstream>
#include <limits>
#include <string>
#include <utility>

#include "plugins/analysis/periodic_orbit.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/scenario/scenario.h"
#include "tests/support/cli_support.h"
#include "tests/support/pins.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::TempDir;

// robot 7 of scripts/robot-classes.py's gymnast class, seed 1: three symmetric orbits at
// qd1 = 8.3 (straight: qd2, qd3 = -0.52, -1.34; two wild ones) and none at 6.9-7.3
Scenario random_gymnast(const TempDir& dir) {
  ChainSpec spec;
  spec.name = "random-gymnast";
  spec.links = {{4.275712028454731, 0.10122133200160399, 0.5112627493904485, 0.23383296410171078},
                {24.362174176502133, 1.1584026528860696, 0.5654643397314014, 0.2519713488526008},
                {25.540490231819522, 2.12325524689597, 0.9232051896088779, 0.3670943901593235}};
  const std::string path = (dir / "gymnast.xml").string();
  make_chain_model(spec, path);
  return load_robot(path);
}

TEST(Shoot, OfSeveralOrbitsTheStraightBodyOneIsReturnedAndTheOthersListed) {
  const TempDir dir;
  const Scenario robot = random_gymnast(dir);
  PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, 8.3);
  ASSERT_GE(orbit.others.size(), 2u);
  for (const PeriodicOrbit::Other& o : orbit.others) {
    EXPECT_LT(orbit.joint_motion, o.joint_motion);
    EXPECT_GT((o.x0 - orbit.x0).norm(), 1.0);  // a different orbit, not the same one twice
    EXPECT_LE(o.residual, ShootOptions{}.return_tol);
  }
  // the straight one: joints that bend little (0.12 measured; the others 0.58 and 1.92)
  EXPECT_LT(orbit.joint_motion, 0.3);
  std::printf("straight orbit at qd1 = 8.3: qd2 %.6f, qd3 %.6f, joint motion %.4f\n", orbit.x0[4],
              orbit.x0[5], orbit.joint_motion);
  EXPECT_NEAR(orbit.x0[4], testing::pins::kStraightOrbitQd2, testing::pins::kOrbitTol);
  EXPECT_NEAR(orbit.x0[5], testing::pins::kStraightOrbitQd3, testing::pins::kOrbitTol);
  // the listing carries the others' multipliers once asked for
  add_multipliers(robot.model.get(), robot.chain, orbit);
  // (on the section's 2n - 1 coordinates)
  EXPECT_EQ(orbit.multipliers.size(), 5);
  for (const PeriodicOrbit::Other& o : orbit.others) EXPECT_EQ(o.multipliers.size(), 5);
  const nlohmann::json j = orbit.to_json();
  EXPECT_EQ(j["others"].size(), orbit.others.size());
  EXPECT_TRUE(j["others"][0].contains("multipliers"));
}

TEST(Shoot, AQd1WithoutAnOrbitNamesTheNearestThatHasOne) {
  const TempDir dir;
  const Scenario robot = random_gymnast(dir);
  try {
    find_symmetric_orbit(robot.model.get(), robot.chain, 7.1);
    FAIL() << "an orbit at qd1 = 7.1";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    const std::string said = "the nearest qd1 with one is ";
    const size_t at = what.find(said);
    ASSERT_NE(at, std::string::npos) << what;
    // and it has one
    const double nearest = std::stod(what.substr(at + said.size()));
    EXPECT_NO_THROW(find_symmetric_orbit(robot.model.get(), robot.chain, nearest));
  }
}

// issue 25: on an implicit 5 ms gymnast the free motion loses energy every revolution, and the
// error says that (not that the step breaks the time symmetry)
// An interrupt stops the grid search and Newton's seeds on every thread, and comes out as
// itself: no seed's failure, no "no periodic orbit" error takes it for a miss
TEST(Shoot, AnInterruptStopsTheShootingWhereverItIs) {
  const TempDir dir;
  const Scenario grm1 = load_robot(testing::model_path("gymnast-grm1.xml"));
  const Scenario wild = random_gymnast(dir);
  // an orbit found, and none (the random gymnast at 7.1: the nearest qd1 with one is sought)
  for (const auto& [robot, qd1] : {std::pair{&grm1, 7.5}, std::pair{&wild, 7.1}}) {
    ShootOptions o;
    o.threads = 2;
    testing::InterruptAfter count(std::numeric_limits<long>::max());
    o.interrupt = count.interrupt();
    try {
      find_symmetric_orbit(robot->model.get(), robot->chain, qd1, o);
    } catch (const std::runtime_error&) {
      // the random gymnast's: no orbit at 7.1
    }
    // the grid, Newton's seeds, the last revolutions (or the nearest qd1's search)
    for (const double fraction : {0.001, 0.5, 0.99}) {
      const long allowed = static_cast<long>(fraction * static_cast<double>(count.polls()));
      testing::InterruptAfter stop(allowed);
      o.interrupt = stop.interrupt();
      EXPECT_THROW(find_symmetric_orbit(robot->model.get(), robot->chain, qd1, o), Interrupted)
          << qd1 << ", " << fraction;
      EXPECT_LE(stop.polls(), allowed + 3);  // 2 threads and the caller waiting for the other
    }
  }
}

TEST(Shoot, AnImplicitModelSaysItsIntegratorLosesEnergy) {
  const TempDir dir;
  std::string xml = testing::slurp(testing::model_path("gymnast-grm1.xml"));
  const std::string rk4 = R"(timestep="0.001" integrator="RK4")";
  ASSERT_NE(xml.find(rk4), std::string::npos);
  xml.replace(xml.find(rk4), rk4.size(), R"(timestep="0.005" integrator="implicit")");
  const std::string path = (dir / "implicit.xml").string();
  std::ofstream(path) << xml;
  const Scenario robot = load_robot(path);
  try {
    find_symmetric_orbit(robot.model.get(), robot.chain, 7.483);
    FAIL() << "a periodic orbit of an implicit model";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the implicit integration changes the energy by"), std::string::npos)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace gymsim
