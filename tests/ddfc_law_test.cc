// The runtime law of eq. (24) on plain matrices, and discrete LQR.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "controllers/ddfc.h"
#include "controllers/ddfc_law.h"
#include "controllers/lqr.h"

namespace gymsim {
namespace {

DdfcCompensator small_controller() {
  DdfcCompensator c;
  c.Ahat = Eigen::Matrix2d::Identity() * 0.5;
  c.Bhat = Eigen::Matrix2d::Identity();
  c.Chat = Eigen::RowVector2d(1, 2);
  c.Dhat = Eigen::RowVector2d(3, 4);
  c.mu = -1;
  return c;
}

TEST(DdfcLaw, FollowsEquation24) {
  const DdfcLaw law(small_controller(), Eigen::Matrix2d::Identity(), 1.0);
  DdfcLawState s = law.initial_state();
  // first crossing: no x(k-1), nothing to feed back
  DdfcLawOutput o = law.step(Eigen::Vector2d(1, 1), s);
  EXPECT_FALSE(o.active);
  EXPECT_EQ(o.u.norm(), 0);
  // second: y = mu (x(k) - x(k-1)) = -(0.1, 0.2); u = Chat xhat + Dhat y with xhat = 0
  o = law.step(Eigen::Vector2d(1.1, 1.2), s);
  ASSERT_TRUE(o.active);
  EXPECT_NEAR(o.y[0], -0.1, 1e-15);
  EXPECT_NEAR(o.y[1], -0.2, 1e-15);
  EXPECT_NEAR(o.u[0], 3 * -0.1 + 4 * -0.2, 1e-15);
  // xhat <- Ahat xhat + Bhat y
  EXPECT_NEAR(s.xhat[0], -0.1, 1e-15);
  EXPECT_NEAR(s.xhat[1], -0.2, 1e-15);
  // third: u now includes Chat xhat
  o = law.step(Eigen::Vector2d(1.1, 1.2), s);
  EXPECT_NEAR(o.u[0], 1 * -0.1 + 2 * -0.2, 1e-15);
}

TEST(DdfcLaw, OutsideEpsilonItIsOffAndResets) {
  const DdfcLaw law(small_controller(), Eigen::Matrix2d::Identity(), 0.5);
  DdfcLawState s = law.initial_state();
  law.step(Eigen::Vector2d(0, 0), s);
  law.step(Eigen::Vector2d(0.1, 0), s);
  ASSERT_GT(s.xhat.norm(), 0);
  const DdfcLawOutput o = law.step(Eigen::Vector2d(1, 0), s);  // |x(k) - x(k-1)| = 0.9 > 0.5
  EXPECT_FALSE(o.active);
  EXPECT_EQ(o.u.norm(), 0);
  EXPECT_EQ(s.xhat.norm(), 0);
  EXPECT_NEAR(o.difference, 0.9, 1e-15);
}

TEST(DdfcLaw, EpsilonIsComparedWithTheWholeDifference) {
  // a projection that drops a component must not widen the capture region
  Eigen::MatrixXd P(2, 3);
  P << 1, 0, 0, 0, 1, 0;
  DdfcCompensator c = small_controller();
  const DdfcLaw law(c, P, 0.5);
  DdfcLawState s = law.initial_state();
  law.step(Eigen::Vector3d(0, 0, 0), s);
  const DdfcLawOutput o = law.step(Eigen::Vector3d(0, 0, 1), s);  // y = 0, difference 1
  EXPECT_FALSE(o.active);
}

TEST(DdfcLaw, SaturatesEachInput) {
  const DdfcLaw law(small_controller(), Eigen::Matrix2d::Identity(), 10.0, 0.5);
  DdfcLawState s = law.initial_state();
  law.step(Eigen::Vector2d(0, 0), s);
  const DdfcLawOutput o = law.step(Eigen::Vector2d(1, 1), s);
  EXPECT_TRUE(o.saturated);
  EXPECT_DOUBLE_EQ(std::abs(o.u[0]), 0.5);
}

TEST(DdfcLaw, RejectsInconsistentInput) {
  EXPECT_THROW(DdfcLaw(small_controller(), Eigen::Matrix3d::Identity(), 1.0),
               std::invalid_argument);
  EXPECT_THROW(DdfcLaw(small_controller(), Eigen::Matrix2d::Identity(), 0.0),
               std::invalid_argument);
  EXPECT_THROW(DdfcLaw(small_controller(), Eigen::Matrix2d::Identity(), 1.0, -1),
               std::invalid_argument);
  const DdfcLaw law(small_controller(), Eigen::Matrix2d::Identity(), 1.0);
  DdfcLawState s = law.initial_state();
  EXPECT_THROW(law.step(Eigen::Vector3d(0, 0, 0), s), std::invalid_argument);
}

TEST(Lqr, SolvesTheRiccatiEquationAndStabilises) {
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 4, m = 2;
    Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); }) / 1.5;
    Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, m, [&] { return g(rng); });
    const LqrResult r =
        discrete_lqr(A, B, Eigen::MatrixXd::Identity(n, n), 0.1 * Eigen::MatrixXd::Identity(m, m));
    EXPECT_LT(r.residual, 1e-10);
    EXPECT_LT(r.spectral_radius, 1.0);
    // optimality: K is the gradient condition of the DARE, B'P(A + BK) + RK = 0
    const Eigen::MatrixXd grad = B.transpose() * r.P * (A + B * r.K) + 0.1 * r.K;
    EXPECT_LT(grad.norm(), 1e-8 * (1 + r.P.norm()));
  }
}

TEST(Lqr, TinyInputMatricesLikeFiveMillisecondPulses) {
  // B ~ 1e-4 per N m and R = 1e-6, as for the gymnast's projected map (docs/ddfc.md)
  Eigen::Matrix2d A;
  A << 0.97, 0.23, -0.23, 0.97;
  Eigen::MatrixXd B(2, 1);
  B << 1e-4, 2e-4;
  const LqrResult r =
      discrete_lqr(A, B, Eigen::Matrix2d::Identity(), 1e-6 * Eigen::MatrixXd::Identity(1, 1));
  EXPECT_LT(r.spectral_radius, 1.0);
  EXPECT_LT(r.residual, 1e-8);
}

TEST(Lqr, RejectsBadWeights) {
  const Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  EXPECT_THROW(discrete_lqr(A, B, -Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(discrete_lqr(A, B, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Zero(1, 1)),
               std::invalid_argument);
  // not stabilisable: an unstable mode B cannot reach
  Eigen::Matrix2d U;
  U << 1.5, 0, 0, 0.5;
  Eigen::MatrixXd Bu(2, 1);
  Bu << 0, 1;
  EXPECT_THROW(discrete_lqr(U, Bu, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Ones(1, 1)),
               std::runtime_error);
}

}  // namespace
}  // namespace gymsim
