// The event-exact loop against the physics: energy conservation, the paper's
// periodic orbits, section location, shooting.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "plugins/analysis/periodic_orbit.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/scenario/scenario.h"
#include "plugins/sim/poincare_map.h"
#include "plugins/sim/simulator.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;
using testing::vec;

// state (q, qd) of a crossing, for distances between section states
Eigen::VectorXd section_state(const Crossing& x) {
  Eigen::VectorXd s(x.qpos.size() + x.qvel.size());
  s << x.qpos, x.qvel;
  return s;
}

Eigen::VectorXd section_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Eigen::VectorXd s(q.size() + qd.size());
  s << q, qd;
  return s;
}

TEST(Simulation, FreeMotionConservesEnergy) {
  // Table 2, case I initial condition (chaotic), 10 s of free motion
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  Simulator sim(robot.model.get(), Section{0, -M_PI, 1});
  sim.set_state(0, vec({-M_PI, 0.1, 0.2}), vec({6.683, 0.222, 3.183}));
  const double e0 = sim.energy();
  double worst = 0;
  while (sim.time() < 10) {
    ASSERT_NE(sim.step(10.0), StepStatus::diverged);
    if (sim.last_crossing().t == sim.time()) continue;
    worst = std::max(worst, std::abs(sim.energy() - e0) / std::abs(e0));
  }
  std::printf("relative energy drift over 10 s: %.3g\n", worst);
  // RK4 at 1 ms: local error ~ (|lambda| dt)^5 with |lambda| ~ 10 /s, accumulated over 1e4
  // steps, is ~1e-9. Measured 3.3e-10; the bound is that estimate with a margin of 3 (a
  // lower-order integrator, a step twice as long or an energy leak in the model exceed it)
  EXPECT_LT(worst, 3e-9);
}

struct OrbitCase {
  const char* model;
  Eigen::VectorXd qvel;
  int revolutions;
  double tolerance;
};

TEST(Simulation, PaperOrbitsReturnToTheHandstand) {
  // paper 1 eq. (38) and sec. 5.2: printed to 3-4 digits, so the return error is
  // ~1e-3, and the free motion near them is chaotic, so for case II and GRM-II
  // (printed values further off) only one revolution is checked
  const std::vector<OrbitCase> cases = {
      {"gymnast-grm1.xml", vec({7.483, -0.278, 4.383}), 10, 2e-3},
      {"gymnast-grm1.xml", vec({0.763, 18.886, -17.648}), 1, 5e-3},
      {"gymnast-grm2.xml", vec({4.525, 8.846, -6.791}), 1, 5e-3},
  };
  for (const OrbitCase& c : cases) {
    const Scenario robot = load_robot(model_path(c.model));
    Simulator sim(robot.model.get(), Section{0, -M_PI, 1});
    const Eigen::VectorXd x0 = section_state(vec({-M_PI, 0, 0}), c.qvel);
    Eigen::VectorXd q = x0.head(3), qd = x0.tail(3);
    double t = 0;
    for (int rev = 1; rev <= c.revolutions; ++rev) {
      auto image = poincare_map(sim, q, qd);
      ASSERT_TRUE(image) << c.model;
      t += image->time;
      q = image->x.qpos;
      qd = image->x.qvel;
      const double err = (section_state(image->x) - x0).norm();
      std::printf("%s qd1=%.3f rev %d: T=%.5f s, |x - x0| = %.3g\n", c.model, c.qvel[0], rev,
                  image->time, err);
      EXPECT_LT(err, c.tolerance) << c.model << " revolution " << rev;
      EXPECT_NEAR(image->time, 0.70, 0.01);
    }
  }
}

TEST(Simulation, SectionCrossingIsLocatedToMachinePrecision) {
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  ModelPtr fine = copy_model(robot.model.get());
  fine->opt.timestep = robot.model->opt.timestep / 100;
  Simulator coarse_sim(robot.model.get(), Section{0, -M_PI, 1});
  Simulator fine_sim(fine.get(), Section{0, -M_PI, 1});
  const Eigen::VectorXd q0 = vec({-M_PI, 0.1, 0.2}), qd0 = vec({6.683, 0.222, 3.183});
  coarse_sim.set_state(0, q0, qd0);
  fine_sim.set_state(0, q0, qd0);
  std::vector<double> coarse_t, fine_t;
  while (coarse_sim.time() < 3) {
    if (coarse_sim.step() == StepStatus::crossed) {
      const Crossing& x = coarse_sim.last_crossing();
      // the located state lies on the section to 1e-12 (the loop aims at 1e-14)
      EXPECT_LT(x.residual, 1e-12);
      EXPECT_LT(std::abs(x.qpos[0] + M_PI), 1e-12);
      coarse_t.push_back(x.t);
    }
  }
  while (fine_sim.time() < 3) {
    if (fine_sim.step() == StepStatus::crossed) fine_t.push_back(fine_sim.last_crossing().t);
  }
  ASSERT_GE(coarse_t.size(), 3u);
  ASSERT_EQ(coarse_t.size(), fine_t.size());
  for (size_t i = 0; i < coarse_t.size(); ++i) {
    std::printf("crossing %zu: t = %.12f (dt = 1 ms), %.12f (dt = 10 us), diff %.3g s\n", i + 1,
                coarse_t[i], fine_t[i], coarse_t[i] - fine_t[i]);
    // RK4's global error at 1 ms over a few seconds of this chaotic motion is ~1e-9 s in the
    // crossing time (measured: 1.0e-10 to 1.42e-9 s); the bound is 7x the largest. The nearest
    // step would be off by ~5e-4 s, a located crossing of a first-order root finder by ~1e-7 s
    EXPECT_NEAR(coarse_t[i], fine_t[i], 1e-8);
  }
}

TEST(Simulation, DownwardSectionsAreCountedOnce) {
  // the same orbit run backwards in time crosses q1 = -pi decreasing once a revolution
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  Simulator sim(robot.model.get(), Section{0, -M_PI, -1});
  auto image = poincare_map(sim, vec({-M_PI, 0, 0}), vec({-7.483, 0.278, -4.383}));
  ASSERT_TRUE(image);
  EXPECT_NEAR(image->time, 0.700, 2e-3);
  EXPECT_EQ(sim.revolutions(), -1);
}

TEST(Shooting, FindsThePaperOrbitCaseI) {
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  const PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, 7.483);
  std::printf("x0 = (%.6f, %.6f, %.6f, %.6f, %.6f, %.6f), T = %.6f s, residual %.3g\n", orbit.x0[0],
              orbit.x0[1], orbit.x0[2], orbit.x0[3], orbit.x0[4], orbit.x0[5], orbit.period,
              orbit.residual);
  // paper 1 eq. (38) prints qd2, qd3 to three decimals
  EXPECT_NEAR(orbit.x0[4], -0.278, 5e-4);
  EXPECT_NEAR(orbit.x0[5], 4.383, 5e-4);
  EXPECT_LT(orbit.residual, 1e-6);
  EXPECT_NEAR(orbit.period, 0.700, 1e-3);
  testing::expect_figure("grm1.period", {orbit.period});  // the README's 0.700033 s
  // the reported orbit really is periodic: ten revolutions stay on it
  Simulator sim(robot.model.get(), Section{0, -M_PI, 1});
  Eigen::VectorXd q = orbit.x0.head(3), qd = orbit.x0.tail(3);
  for (int i = 0; i < 10; ++i) {
    auto image = poincare_map(sim, q, qd);
    ASSERT_TRUE(image);
    q = image->x.qpos;
    qd = image->x.qvel;
  }
  // ten returns of the shot orbit: measured 1.4e-8 off its start (the shooting's residual,
  // grown along the family's neutral direction); the bound 1e-6
  EXPECT_LT((section_state(q, qd) - orbit.x0).norm(), 1e-6);
}

TEST(Shooting, FindsCaseIIAndGrm2FromTheirGuesses) {
  struct Case {
    const char* model;
    double qd1, qd2, qd3;
    double printed_offset;  // how far the printed (qd2, qd3) may lie from the orbit
  };
  for (const Case& c :
       {// eq. (38) case II: printed to 3 decimals
        Case{"gymnast-grm1.xml", 0.763, 18.886, -17.648, 2e-2},
        // sec. 5.2: the printed point lies 0.040 (qd2) and 0.017 (qd3) off the symmetric
        // orbit with the same qd1 and still returns within 4e-3, so the map is nearly
        // neutral along that offset; the orbit found returns within 1e-7
        Case{"gymnast-grm2.xml", 4.525, 8.846, -6.791, 5e-2}}) {
    const Scenario robot = load_robot(model_path(c.model));
    ShootOptions options;
    options.guess = vec({c.qd2, c.qd3});
    const PeriodicOrbit orbit =
        find_symmetric_orbit(robot.model.get(), robot.chain, c.qd1, options);
    std::printf("%s qd1=%.3f: qd2=%.5f qd3=%.5f T=%.5f residual %.3g\n", c.model, c.qd1,
                orbit.x0[4], orbit.x0[5], orbit.period, orbit.residual);
    EXPECT_NEAR(orbit.x0[4], c.qd2, c.printed_offset);
    EXPECT_NEAR(orbit.x0[5], c.qd3, c.printed_offset);
    // case II runs with joint rates of ~19 rad/s, so its residual is larger
    EXPECT_LT(orbit.residual, 1e-5);
  }
}

// A step begun with begin_step() (MuJoCo's position and velocity stages computed first, the
// input committed after them) ends bit-identical to a plain mj_step with that input: under
// RK4 (finished by hand), Euler and implicit (mj_step2), across section crossings and a final
// fractional step.
TEST(Simulation, BegunStepEqualsPlainStep) {
  for (const int integrator : {int(mjINT_RK4), int(mjINT_EULER), int(mjINT_IMPLICIT)}) {
    const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
    ModelPtr model = copy_model(robot.model.get());
    model->opt.integrator = integrator;
    Simulator begun(model.get(), Section{0, -M_PI, 1}), plain(model.get(), Section{0, -M_PI, 1});
    for (Simulator* sim : {&begun, &plain})
      sim->set_state(0, vec({-M_PI, 0.1, 0.2}), vec({6.683, 0.222, 3.183}));
    int crossings = 0;
    while (plain.time() < 3.0) {
      // an input that depends on the state, as a per-step law's does
      const Eigen::VectorXd u = 5 * vec({std::sin(plain.qpos()[1]), std::cos(plain.qvel()[2])});
      const mjData* stages = begun.begin_step();
      ASSERT_NE(stages, nullptr) << begun.divergence();
      EXPECT_EQ(stages->qpos[0], plain.qpos()[0]);
      begun.set_torque(u);
      plain.set_torque(u);
      const StepStatus a = begun.step(3.0), b = plain.step(3.0);
      ASSERT_EQ(a, b);
      ASSERT_NE(a, StepStatus::diverged);
      crossings += a == StepStatus::crossed;
      ASSERT_EQ(begun.time(), plain.time());
      for (int i = 0; i < model->nq; ++i) {
        ASSERT_EQ(begun.qpos()[i], plain.qpos()[i]) << "t = " << plain.time();
        ASSERT_EQ(begun.qvel()[i], plain.qvel()[i]) << "t = " << plain.time();
      }
    }
    EXPECT_GE(crossings, 3);  // the crossings' re-integrations were exercised
  }
}

// set_state leaves MuJoCo's state as mj_resetData does, without clearing the arena, which
// mj_step never reads: a simulator that has run before, set to a state, steps on bit-identical
// to a fresh mjData after mj_resetData and plain mj_step, under each integrator, with and
// without a joint limit that acts from the first step (the constraint solver runs: Newton, and
// PGS, whose warm start reads the last step's constraint forces)
TEST(Simulation, SetStateStepsAsAResetData) {
  for (const int integrator : {int(mjINT_RK4), int(mjINT_EULER), int(mjINT_IMPLICIT)}) {
    // no limit, or a limit on q3 solved by Newton or by PGS
    for (const std::optional<int> solver :
         {std::optional<int>(), std::optional<int>(mjSOL_NEWTON), std::optional<int>(mjSOL_PGS)}) {
      const bool limited = solver.has_value();
      const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
      ModelPtr model = copy_model(robot.model.get());
      model->opt.integrator = integrator;
      if (limited) {  // q3 within +-0.3 rad
        model->opt.solver = *solver;
        model->jnt_limited[2] = 1;
        model->jnt_range[4] = -0.3;
        model->jnt_range[5] = 0.3;
      }
      Section none;
      none.enabled = false;
      Simulator sim(model.get(), none);
      // a run before, its last steps pressing on the limit (constraint forces left behind)
      sim.set_state(0, vec({0.5, -0.2, 0.3}), vec({1, 2, 3}));
      for (int i = 0; i < 5; ++i) ASSERT_NE(sim.step(), StepStatus::diverged);
      // q3 on the limit, moving out: the constraint acts from the first step
      const Eigen::VectorXd q = vec({-M_PI, 0.1, 0.3}), qd = vec({6.683, 0.222, 3.183});
      sim.set_state(0, q, qd);
      DataPtr plain = make_data(model.get());
      mj_resetData(model.get(), plain.get());
      Eigen::Map<Eigen::VectorXd>(plain->qpos, 3) = q;
      Eigen::Map<Eigen::VectorXd>(plain->qvel, 3) = qd;
      double reach = 0;
      for (int i = 0; i < 2000; ++i) {
        ASSERT_NE(sim.step(), StepStatus::diverged);
        mj_step(model.get(), plain.get());
        reach = std::max(reach, std::abs(plain->qpos[2]));
        for (int j = 0; j < 3; ++j) {
          ASSERT_EQ(sim.qpos()[j], plain->qpos[j])
              << integrator << " " << solver.value_or(-1) << " step " << i;
          ASSERT_EQ(sim.qvel()[j], plain->qvel[j])
              << integrator << " " << solver.value_or(-1) << " step " << i;
        }
      }
      if (limited) {
        EXPECT_GT(reach, 0.29);  // the limit bound
      }
    }
  }
}

TEST(Simulation, DivergenceIsReportedNotHidden) {
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  Simulator sim(robot.model.get(), Section{0, -M_PI, 1});
  sim.set_state(0, vec({0, 0, 0}), vec({0, 0, 0}));
  sim.set_torque(vec({1e300, -1e300}));
  StepStatus s = StepStatus::ok;
  for (int i = 0; i < 100 && s != StepStatus::diverged; ++i) s = sim.step();
  EXPECT_EQ(s, StepStatus::diverged);
  EXPECT_FALSE(sim.divergence().empty());
  EXPECT_TRUE(sim.qpos().allFinite());

  // a finite state beyond MuJoCo's limits (1e10): its position/velocity check resets the
  // data inside begin_step(); that is a divergence too, and the state is put back
  Simulator begun(robot.model.get(), Section{0, -M_PI, 1});
  begun.set_state(0, vec({0.4, 2, 0}), vec({2e10, 0, 0}));
  EXPECT_EQ(begun.begin_step(), nullptr);
  EXPECT_FALSE(begun.divergence().empty());
  EXPECT_EQ(begun.qpos(), vec({0.4, 2, 0}));
  EXPECT_EQ(begun.qvel(), vec({2e10, 0, 0}));
}

}  // namespace
}  // namespace gymsim
