// The runtime law of eq. (24) on plain matrices, and discrete LQR (SLICOT SB02OD, checked
// against the structure-preserving doubling iteration of tests/support/riccati_doubling.h).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "controllers/ddfc.h"
#include "controllers/ddfc_law.h"
#include "controllers/lqr.h"
#include "tests/support/riccati_doubling.h"
#include "tests/support/test_support.h"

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

// The gain schedule: the fast compensator from below `below` until `leave`, the capture one
// above, off (and reset) beyond epsilon; xhat carries over a change of stage.
TEST(DdfcLaw, TheScheduleSwitchesStagesWithHysteresis) {
  DdfcCompensator fast = small_controller();
  fast.Dhat = Eigen::RowVector2d(30, 40);
  const DdfcLaw law(small_controller(), Eigen::Matrix2d::Identity(), 1.0, 0,
                    DdfcFastStage{fast, {}, 0.05, 0.2});
  ASSERT_TRUE(law.scheduled());
  DdfcLawState s = law.initial_state();
  law.step(Eigen::Vector2d(0, 0), s);
  DdfcLawOutput o = law.step(Eigen::Vector2d(0.1, 0), s);  // 0.1: capture stage
  EXPECT_EQ(o.stage, 0);
  EXPECT_NEAR(o.u[0], 3 * -0.1, 1e-15);
  ASSERT_NEAR(s.xhat[0], -0.1, 1e-15);
  o = law.step(Eigen::Vector2d(0.13, 0), s);  // 0.03 < below: fast, on the same xhat
  EXPECT_EQ(o.stage, 1);
  EXPECT_NEAR(o.u[0], 1 * -0.1 + 30 * -0.03, 1e-15);
  EXPECT_NEAR(s.xhat[0], 0.5 * -0.1 - 0.03, 1e-15);
  o = law.step(Eigen::Vector2d(0.23, 0), s);  // 0.1 < leave: still fast
  EXPECT_EQ(o.stage, 1);
  EXPECT_NEAR(o.u[0], 1 * -0.08 + 30 * -0.1, 1e-15);
  o = law.step(Eigen::Vector2d(0.53, 0), s);  // 0.3 >= leave: the capture stage again
  EXPECT_EQ(o.stage, 0);
  EXPECT_NEAR(o.u[0], 1 * (0.5 * -0.08 - 0.1) + 3 * -0.3, 1e-15);
  o = law.step(Eigen::Vector2d(0.63, 0), s);  // 0.1: not below `below`, stays in capture
  EXPECT_EQ(o.stage, 0);
  law.step(Eigen::Vector2d(0.64, 0), s);  // fast
  EXPECT_EQ(s.stage, 1);
  o = law.step(Eigen::Vector2d(2.64, 0), s);  // beyond epsilon: off, back to capture
  EXPECT_FALSE(o.active);
  EXPECT_EQ(o.stage, 0);
  EXPECT_EQ(s.stage, 0);
  EXPECT_EQ(s.xhat.norm(), 0);
  // with u_max, the fast stage acts only where its own pulse fits within it
  const DdfcLaw limited(small_controller(), Eigen::Matrix2d::Identity(), 1.0, 0.5,
                        DdfcFastStage{fast, {}, 0.05, 0.2});
  s = limited.initial_state();
  limited.step(Eigen::Vector2d(0, 0), s);
  o = limited.step(Eigen::Vector2d(0.03, 0), s);  // fast: 30 * 0.03 = 0.9 > 0.5
  EXPECT_EQ(o.stage, 0);
  EXPECT_NEAR(o.u[0], 3 * -0.03, 1e-15);
  o = limited.step(Eigen::Vector2d(0.031, 0), s);  // 1 * -0.03 + 30 * -0.001, within 0.5
  EXPECT_EQ(o.stage, 1);
  EXPECT_NEAR(o.u[0], -0.06, 1e-15);
  EXPECT_FALSE(o.saturated);
  EXPECT_THROW(DdfcLaw(small_controller(), Eigen::Matrix2d::Identity(), 1.0, 0,
                       DdfcFastStage{fast, {}, 0.3, 0.2}),
               std::invalid_argument);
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
    // SLICOT's solution is backward stable: measured 3.5e-14 over the 20 systems; 1e-11
    EXPECT_LT(grad.norm(), 1e-11 * (1 + r.P.norm()));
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
  EXPECT_LT(r.residual, 1e-11);  // measured 3.6e-14 on this badly scaled B; as above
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

// |DARE residual|_F of P, with K = -(R + B'PB)^-1 B'PA
double dare_residual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                     const Eigen::MatrixXd& P, const Eigen::MatrixXd& K) {
  return (Q + A.transpose() * P * A - P + A.transpose() * P * B * K).norm();
}

// sep = sigma_min(Acl' (x) Acl' - I), Acl = A + BK: |L^-1|_F = 1 / sep for the linearised
// DARE L(dP) = Acl' dP Acl - dP, so a P with residual E lies within |E|_F / sep of the exact
// solution (to first order).
double dare_separation(const Eigen::MatrixXd& Acl) {
  const Eigen::Index n = Acl.rows();
  Eigen::MatrixXd L(n * n, n * n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) L.block(i * n, j * n, n, n) = Acl(j, i) * Acl.transpose();
  L -= Eigen::MatrixXd::Identity(n * n, n * n);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(L).singularValues().minCoeff();
}

struct Agreement {
  double dP = 0, dK = 0;        // |P_s - P_d|_F / |P_d|_F, the same for K
  double tol_P = 0, tol_K = 0;  // what the numerics allow for them
  double residual = 0;          // SB02OD's, |E_s|_F / (1 + |P_s|_F)
  double kappa = 0;             // (|Q| + |A|^2 |P| + |P|) / (sep |P|), relative condition of P
};

// SB02OD (discrete_lqr) against doubling. Both P have a residual E; evaluating it in floating
// point adds at most ~ n eps (|Q| + |A|^2 |P| + |P|) =: n eps scale. Each P is then within
// (|E| + n eps scale) / sep of the exact one, so |P_s - P_d| <= (|E_s| + |E_d| + 2 n eps scale)
// / sep to first order; dK = -S^-1 B' dP Acl (S = R + B'PB) adds |S^-1 B'|_2 |Acl|_2 |dP|, and
// forming K adds n eps cond(S) |K|. A factor 10 covers the second-order terms. (A wrong, e.g.
// non-stabilising, solution of either would differ by O(|P|).)
Agreement compare_with_doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const LqrResult s = discrete_lqr(A, B, Q, R);
  const testing::DoublingResult d = testing::riccati_doubling(A, B, Q, R);
  EXPECT_TRUE(d.finite);
  const double eps = std::numeric_limits<double>::epsilon(), n = static_cast<double>(A.rows());
  const Eigen::MatrixXd Acl = A + B * s.K;
  const double sep = dare_separation(Acl);
  const double scale = Q.norm() + A.norm() * A.norm() * s.P.norm() + s.P.norm();
  const double bound_P =
      10 *
      (dare_residual(A, B, Q, s.P, s.K) + dare_residual(A, B, Q, d.P, d.K) + 2 * n * eps * scale) /
      sep;
  const Eigen::MatrixXd S = R + B.transpose() * s.P * B;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(S).singularValues();
  const auto op = [](const Eigen::MatrixXd& M) {
    return Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);
  };
  const double bound_K = op(S.ldlt().solve(B.transpose())) * op(Acl) * bound_P +
                         10 * n * eps * sv(0) / sv(sv.size() - 1) * s.K.norm();
  Agreement g;
  g.dP = (s.P - d.P).norm() / d.P.norm();
  g.dK = (s.K - d.K).norm() / d.K.norm();
  g.tol_P = bound_P / d.P.norm();
  g.tol_K = bound_K / d.K.norm();
  g.residual = s.residual;
  g.kappa = scale / (sep * s.P.norm());
  return g;
}

void keep_worst(Agreement& worst, const Agreement& g) {
  worst.dP = std::max(worst.dP, g.dP);
  worst.dK = std::max(worst.dK, g.dK);
  worst.tol_P = std::max(worst.tol_P, g.tol_P);
  worst.tol_K = std::max(worst.tol_K, g.tol_K);
  worst.residual = std::max(worst.residual, g.residual);
  worst.kappa = std::max(worst.kappa, g.kappa);
}

// min over the eigenvalues lambda of A outside the open unit disc of sigma_min([A - lambda I, B])
double stabilisability_margin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const Eigen::Index n = A.rows();
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  double margin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(eig[i]) < 1) continue;
    Eigen::MatrixXcd M(n, n + B.cols());
    M << A.cast<std::complex<double>>() - eig[i] * Eigen::MatrixXcd::Identity(n, n),
        B.cast<std::complex<double>>();
    margin = std::min(margin, Eigen::JacobiSVD<Eigen::MatrixXcd>(M).singularValues().minCoeff());
  }
  return margin;
}

TEST(Lqr, AgreesWithDoublingOnRandomStabilisableSystems) {
  std::mt19937 rng(13);
  for (const double r : {1e-6, 1e-2, 1.0}) {
    Agreement worst;
    int cases = 0;
    for (const int n : {5, 6})
      for (const int m : {2, 3})
        for (int trial = 0; trial < 10; ++trial, ++cases) {
          // spectral radius ~1.3: a few unstable modes; B generic, hence controllable
          const Eigen::MatrixXd A = 1.3 / std::sqrt(n) * testing::randn(rng, n, n);
          const Eigen::MatrixXd B = testing::randn(rng, n, m);
          ASSERT_GT(stabilisability_margin(A, B), 1e-3);
          const Agreement g = compare_with_doubling(A, B, Eigen::MatrixXd::Identity(n, n),
                                                    r * Eigen::MatrixXd::Identity(m, m));
          const std::string where = "n " + std::to_string(n) + " m " + std::to_string(m) + " r " +
                                    std::to_string(r) + " trial " + std::to_string(trial);
          EXPECT_LE(g.dP, g.tol_P) << where;
          EXPECT_LE(g.dK, g.tol_K) << where;
          EXPECT_LT(g.residual, 1e-12) << where;  // backward stable: eps-level residual
          keep_worst(worst, g);
        }
    std::printf(
        "r %g, %d cases: SB02OD against doubling, max relative difference P %.3g, K %.3g "
        "(largest allowed %.3g, %.3g); SB02OD residual <= %.3g; condition <= %.3g\n",
        r, cases, worst.dP, worst.dK, worst.tol_P, worst.tol_K, worst.residual, worst.kappa);
  }
}

TEST(Lqr, ThrowsOnAnUncontrollableUnstableMode) {
  std::mt19937 rng(5);
  const int n = 5, m = 2;
  // x = T z; z(5) evolves as 1.5 z(5) whatever u does, the rest is random and controllable
  Eigen::MatrixXd Az = Eigen::MatrixXd::Zero(n, n), Bz = Eigen::MatrixXd::Zero(n, m);
  Az.topLeftCorner(n - 1, n - 1) = testing::randn(rng, n - 1, n - 1) / 2;
  Az.topRightCorner(n - 1, 1) = testing::randn(rng, n - 1, 1);
  Bz.topRows(n - 1) = testing::randn(rng, n - 1, m);
  const Eigen::MatrixXd T = testing::randn(rng, n, n) + 3 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
  for (const double r : {1e-6, 1e-2, 1.0}) {
    const Eigen::MatrixXd R = r * Eigen::MatrixXd::Identity(m, m);
    Az(n - 1, n - 1) = 1.5;
    const Eigen::MatrixXd A = T * Az * T.inverse(), B = T * Bz;
    try {
      discrete_lqr(A, B, Q, R);
      ADD_FAILURE() << "r " << r << ": no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("stabilisable"), std::string::npos) << e.what();
      std::printf("r %g: %s\n", r, e.what());
    }
    // the same mode at 0.5 is uncontrollable but stable: (A, B) is stabilisable
    Az(n - 1, n - 1) = 0.5;
    const Eigen::MatrixXd As = T * Az * T.inverse();
    const LqrResult ok = discrete_lqr(As, B, Q, R);
    EXPECT_LT(ok.spectral_radius, 1.0);
    const Eigen::VectorXcd eig =
        Eigen::EigenSolver<Eigen::MatrixXd>(As + B * ok.K, false).eigenvalues();
    // the mode stays where it is: measured 1.9e-15 (rounding of a 2x2 eigenvalue); 1e-11
    EXPECT_LT((eig.array() - 0.5).abs().minCoeff(), 1e-11);
  }
}

TEST(Lqr, MarginalModesThatAreControllable) {
  // A orthogonal: every eigenvalue on the unit circle, a complex pair at least; B generic
  std::mt19937 rng(21);
  for (const int n : {5, 6})
    for (const double r : {1e-6, 1e-2, 1.0}) {
      const Eigen::MatrixXd A =
          Eigen::HouseholderQR<Eigen::MatrixXd>(testing::randn(rng, n, n)).householderQ();
      const Eigen::MatrixXd B = testing::randn(rng, n, 2);
      const Eigen::VectorXcd open = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
      ASSERT_LT((open.array().abs() - 1).abs().maxCoeff(), 1e-12);
      ASSERT_GT(stabilisability_margin(A, B), 1e-3);
      const LqrResult s =
          discrete_lqr(A, B, Eigen::MatrixXd::Identity(n, n), r * Eigen::MatrixXd::Identity(2, 2));
      EXPECT_LT(s.spectral_radius, 1.0);
      const Agreement g = compare_with_doubling(A, B, Eigen::MatrixXd::Identity(n, n),
                                                r * Eigen::MatrixXd::Identity(2, 2));
      EXPECT_LE(g.dP, g.tol_P) << "n " << n << " r " << r;
      EXPECT_LE(g.dK, g.tol_K) << "n " << n << " r " << r;
      std::printf(
          "marginal n %d r %g: spectral radius %.6f, relative difference P %.3g, K %.3g "
          "(allowed %.3g, %.3g)\n",
          n, r, s.spectral_radius, g.dP, g.dK, g.tol_P, g.tol_K);
      // with Q = 0 the cost does not see those modes: the symplectic pencil keeps them on the
      // unit circle and there is no stabilising solution
      EXPECT_THROW(
          discrete_lqr(A, B, Eigen::MatrixXd::Zero(n, n), r * Eigen::MatrixXd::Identity(2, 2)),
          std::runtime_error);
    }
}

}  // namespace
}  // namespace gymsim
