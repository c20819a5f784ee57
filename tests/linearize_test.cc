// Jacobians of the Poincaré map: finite differences against the variational
// route, step halving, threads against serial, and the structure energy conservation
// predicts (eigenvalue 1 along the family, 0 for q1 in full coordinates; docs/ddfc.md).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "plugins/analysis/linearize.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;
using testing::vec;

struct Orbit {
  Scenario robot;
  PeriodicOrbit orbit;
};

Orbit orbit(const char* model, double qd1, double qd2, double qd3) {
  Orbit o{load_robot(model_path(model)), {}};
  ShootOptions options;
  options.guess = vec({qd2, qd3});
  o.orbit = find_symmetric_orbit(o.robot.model.get(), o.robot.chain, qd1, options);
  return o;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

const Section kHandstand{0, -M_PI, 1};

TEST(Linearize, FiniteDifferencesAgreeWithTheVariationalRoute) {
  // both routes carry ~1e-9..1e-8 relative error for case I and GRM-II (FD
  // rounding over the crossing location, per-step differences compounded over
  // ~700 steps); for case II (joint rates ~19 rad/s) the
  // variational product has a floor of 1e-6 that does not move when the FD step
  // goes from 1e-5 to 1e-6. Both bounds are well inside the 1e-4.
  struct Case {
    const char* model;
    double qd1, qd2, qd3, tolerance;
  };
  for (const Case& c : {Case{"gymnast-grm1.xml", 7.483, -0.278, 4.383, 1e-6},
                        Case{"gymnast-grm1.xml", 0.763, 18.886, -17.648, 1e-5},
                        Case{"gymnast-grm2.xml", 4.525, 8.8, -6.8, 1e-6}}) {
    const Orbit o = orbit(c.model, c.qd1, c.qd2, c.qd3);
    const double tolerance = c.tolerance;
    const mjModel* m = o.robot.model.get();
    const PoincareLinearization lin = linearize_poincare_map(m, kHandstand, o.orbit.x0);
    const Eigen::MatrixXd Av = variational_poincare_jacobian(m, kHandstand, o.orbit.x0);
    const double diff = relative(lin.A, Av);
    std::printf("qd1 = %.3f: |A_fd - A_var| / |A_var| = %.3g\n", o.orbit.x0[3], diff);
    EXPECT_LT(diff, tolerance);
  }
}

TEST(Linearize, HalvingTheStepsChangesLittle) {
  const Orbit o = orbit("gymnast-grm1.xml", 7.483, -0.278, 4.383);
  LinearizeOptions options;
  const PoincareLinearization a =
      linearize_poincare_map(o.robot.model.get(), kHandstand, o.orbit.x0, options);
  options.state_step /= 2;
  options.input_step /= 2;
  const PoincareLinearization b =
      linearize_poincare_map(o.robot.model.get(), kHandstand, o.orbit.x0, options);
  std::printf("step halving: A changes %.3g, B changes %.3g (relative)\n", relative(b.A, a.A),
              relative(b.B, a.B));
  // central differences: halving their steps moves A by 2.9e-10 and B by 7.0e-9 (measured,
  // the O(delta^2) truncation and the rounding eps / delta); the bound 1e-7 is 14x B's
  EXPECT_LT(relative(b.A, a.A), 1e-7);
  EXPECT_LT(relative(b.B, a.B), 1e-7);
}

TEST(Linearize, ThreadsGiveTheSerialResultBitForBit) {
  const Orbit o = orbit("gymnast-grm2.xml", 4.525, 8.8, -6.8);
  LinearizeOptions serial, parallel;
  serial.threads = 1;
  parallel.threads = 3;
  const auto a = linearize_poincare_map(o.robot.model.get(), kHandstand, o.orbit.x0, serial);
  const auto b = linearize_poincare_map(o.robot.model.get(), kHandstand, o.orbit.x0, parallel);
  EXPECT_TRUE((a.A.array() == b.A.array()).all());
  EXPECT_TRUE((a.B.array() == b.B.array()).all());
}

TEST(Linearize, FamilyEigenvalueOneAndQ1EigenvalueZero) {
  const Orbit o = orbit("gymnast-grm1.xml", 7.483, -0.278, 4.383);
  const mjModel* m = o.robot.model.get();
  LinearizeOptions full;
  full.full = true;
  const auto reduced = linearize_poincare_map(m, kHandstand, o.orbit.x0);
  const auto six = linearize_poincare_map(m, kHandstand, o.orbit.x0, full);
  ASSERT_EQ(reduced.A.rows(), 5);
  ASSERT_EQ(six.A.rows(), 6);
  auto nearest = [](const Eigen::MatrixXd& A, double target) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    double best = INFINITY;
    for (auto e : es.eigenvalues()) best = std::min(best, std::abs(e - target));
    return best;
  };
  // the family of periodic orbits: an eigenvalue 1, to the finite differences' accuracy
  // (measured 2.8e-10 from 1 in both coordinates; the bound 1e-8)
  EXPECT_LT(nearest(reduced.A, 1.0), 1e-8);
  EXPECT_LT(nearest(six.A, 1.0), 1e-8);
  // q1 is always at the level on the section: a zero row in full coordinates
  EXPECT_LT(six.A.row(0).norm(), 1e-12);
  EXPECT_LT(nearest(six.A, 0.0), 1e-9);
  // the free map on the section is symplectic: case I's other multipliers lie on the unit circle
  // (measured within 7.8e-9 of it: the finite differences' error; the bound 1e-7)
  Eigen::EigenSolver<Eigen::MatrixXd> es(reduced.A, false);
  for (auto e : es.eigenvalues()) EXPECT_NEAR(std::abs(e), 1.0, 1e-7);
}

TEST(Linearize, MjdTransitionFdIsOffUnderRk4InMujoco222) {
  // Why the variational route differences mj_step itself: mjd_transitionFD's
  // velocity columns do not match mj_step under RK4 (they do under Euler).
  // If this starts failing, MuJoCo fixed it and the variational route may use it.
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  ModelPtr m = copy_model(robot.model.get());
  DataPtr d = make_data(m.get());
  const Eigen::VectorXd q = vec({-M_PI, 0.1, 0.2}), qd = vec({6.683, 0.222, 3.183});
  auto mjd = [&] {
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> A;
    Eigen::Map<Eigen::VectorXd>(d->qpos, 3) = q;
    Eigen::Map<Eigen::VectorXd>(d->qvel, 3) = qd;
    mj_forward(m.get(), d.get());
    mjd_transitionFD(m.get(), d.get(), 1e-6, 1, A.data(), nullptr, nullptr, nullptr);
    return Eigen::MatrixXd(A);
  };
  auto ours = [&] { return step_transition_jacobian(m.get(), d.get(), q, qd, m->opt.timestep); };
  const double rk4 = (mjd() - ours()).cwiseAbs().maxCoeff();
  m->opt.integrator = mjINT_EULER;
  const double euler = (mjd() - ours()).cwiseAbs().maxCoeff();
  std::printf("max |mjd_transitionFD - centred mj_step|: RK4 %.3g, Euler %.3g\n", rk4, euler);
  EXPECT_GT(rk4, 1e-5);
  EXPECT_LT(euler, 1e-8);
}

TEST(Linearize, RejectsAStateOffTheSection) {
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  EXPECT_THROW(linearize_poincare_map(robot.model.get(), kHandstand,
                                      vec({-3.0, 0, 0, 7.483, -0.278, 4.383})),
               std::invalid_argument);
  EXPECT_THROW(linearize_poincare_map(robot.model.get(), kHandstand, vec({-M_PI, 0, 0, 7.483})),
               std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
