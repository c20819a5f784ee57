// The motion across a periodic orbit (analysis/transverse.h) against the Poincare map's own
// Jacobians (analysis/linearize.h), two independent derivations of one thing, and the periodic
// LQR (controllers/periodic_lqr.h) against the algebraic one.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "controllers/lqr.h"
#include "controllers/periodic_lqr.h"
#include "plugins/analysis/linearize.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/analysis/transverse.h"
#include "plugins/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;

// A_{N-1} ... A_0 is the Poincare map's A in section coordinates, and the steps' B_i carried
// to the section and summed over a pulse are its B. The map's A by central differences has an
// error of ~1e-9 (linearize.h), the product of 700 one-step Jacobians by central differences
// (1e-6 relative steps) ~1e-8 relative: they agree to 1e-6, two decades above either.
TEST(Transverse, TheRevolutionsProductIsThePoincareMap) {
  // GRM-I's giant swing of eq. (38) I and GRM-II's of Table 4 (the scenarios' design orbits)
  const struct {
    const char* file;
    double qd1;
    Eigen::Vector2d guess;
  } orbits[] = {{"gymnast-grm1.xml", 7.483, {-0.278, 4.383}},
                {"gymnast-grm2.xml", 4.525, {8.846, -6.791}}};
  for (const auto& c : orbits) {
    SCOPED_TRACE(c.file);
    const Scenario robot = load_robot(model_path(c.file));
    ShootOptions shoot;
    shoot.guess = c.guess;
    const PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, c.qd1, shoot);
    const TransverseLinearization t =
        transverse_linearization(robot.model.get(), robot.chain, orbit);
    ASSERT_EQ(t.x.size(), t.size() + 1);
    EXPECT_NEAR(t.phase.back() - t.phase.front(), 2 * M_PI, 1e-9);
    const Eigen::Index dim = 2 * robot.chain.n - 1;
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(dim, dim);
    for (const Eigen::MatrixXd& A : t.A) M = A * M;
    LinearizeOptions o;
    o.tau = 0.01;
    const Section section{0, robot.chain.top_angle, 1};
    const PoincareLinearization lin =
        linearize_poincare_map(robot.model.get(), section, orbit.x0, o);
    EXPECT_LT((M - lin.A).norm() / lin.A.norm(), 1e-6);
    // a pulse of 10 ms: the first ten steps' inputs, each carried to the section
    const size_t pulse = static_cast<size_t>(std::lround(*o.tau / robot.model->opt.timestep));
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(dim, robot.chain.n - 1);
    for (size_t i = 0; i < pulse; ++i) {
      Eigen::MatrixXd carried = t.B[i];
      for (size_t j = i + 1; j < t.size(); ++j) carried = t.A[j] * carried;
      B += carried;
    }
    // B of the pulse is linear in u only to first order: the map's by differences of 0.1 N m
    // carries a second-order part of ~1e-6 relative
    EXPECT_LT((B - lin.B).norm() / lin.B.norm(), 1e-5);
  }
}

TEST(Transverse, ThePhaseIndexFindsTheStepOfAnyRevolution) {
  const Scenario robot = load_robot(model_path("gymnast-grm1.xml"));
  const PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, 7.483);
  const TransverseLinearization t = transverse_linearization(robot.model.get(), robot.chain, orbit);
  for (size_t i = 0; i < t.size(); i += 37) {
    const double mid = 0.5 * (t.phase[i] + t.phase[i + 1]);
    EXPECT_EQ(t.index(mid), i);
    EXPECT_EQ(t.index(mid + 2 * M_PI), i);
    EXPECT_EQ(t.index(mid - 6 * M_PI), i);
    // on the orbit the transverse offset is zero (to the orbit's residual)
    const Eigen::Index n = robot.chain.n;
    EXPECT_LT(t.error(i, t.x[i].head(n), t.x[i].tail(n)).norm(), 1e-12);
  }
}

// One period of a constant system is the algebraic LQR; a cycle of N copies of it too.
TEST(PeriodicLqr, ACycleOfOneSystemIsTheAlgebraicLqr) {
  std::mt19937 rng(7);
  const Eigen::MatrixXd A = testing::randn(rng, 4, 4), B = testing::randn(rng, 4, 2);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(4, 4),
                        R = 0.3 * Eigen::MatrixXd::Identity(2, 2);
  const LqrResult algebraic = discrete_lqr(A, B, Q, R);
  for (size_t N : {1u, 5u}) {
    const PeriodicLqrResult p =
        periodic_lqr(std::vector<Eigen::MatrixXd>(N, A), std::vector<Eigen::MatrixXd>(N, B), Q, R);
    for (size_t i = 0; i < N; ++i) {
      EXPECT_LT((p.K[i] - algebraic.K).norm(), 1e-8 * algebraic.K.norm()) << N;
      EXPECT_LT((p.P[i] - algebraic.P).norm(), 1e-8 * algebraic.P.norm()) << N;
    }
    EXPECT_NEAR(p.spectral_radius, std::pow(algebraic.spectral_radius, N), 1e-8);
  }
}

// A periodic pair whose every member is unstable alone: the gains stabilise the monodromy,
// and each K_i is the optimum of its step given P_{i+1} (the Riccati step, checked directly)
TEST(PeriodicLqr, StabilisesAPeriodicSystem) {
  std::mt19937 rng(11);
  std::vector<Eigen::MatrixXd> A, B;
  for (int i = 0; i < 3; ++i) {
    A.push_back(1.5 * testing::randn(rng, 3, 3));
    B.push_back(testing::randn(rng, 3, 1));
  }
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3, 3), R = Eigen::MatrixXd::Identity(1, 1);
  const PeriodicLqrResult p = periodic_lqr(A, B, Q, R);
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(3, 3);
  for (int i = 0; i < 3; ++i) M = (A[i] + B[i] * p.K[i]) * M;
  EXPECT_NEAR(Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues().cwiseAbs().maxCoeff(),
              p.spectral_radius, 1e-12);
  EXPECT_LT(p.spectral_radius, 1);
  for (int i = 0; i < 3; ++i) {
    const Eigen::MatrixXd& next = p.P[(i + 1) % 3];
    const Eigen::MatrixXd K =
        -(R + B[i].transpose() * next * B[i]).inverse() * B[i].transpose() * next * A[i];
    // the same formula from the stored P: measured 3e-12 relative (an inverse's rounding, cond
    // of R + B'PB); 1e-8 leaves that room and is far below another P's gain
    EXPECT_LT((K - p.K[i]).norm(), 1e-8 * K.norm());
  }
  EXPECT_THROW(periodic_lqr({}, {}, Q, R), std::invalid_argument);
  EXPECT_THROW(periodic_lqr(A, B, Q, -R), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
