// Lyapunov spectrum: the QR core on a map with known exponents, and the free
// gymnast's structure (a conservative flow: the exponents sum to zero in pairs).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>

#include "plugins/analysis/lyapunov.h"
#include "plugins/scenario/scenario.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

TEST(Lyapunov, KnownLinearMap) {
  // x(k+1) = M x(k) with M = R U R^T, U upper triangular: the exponents are log|U_ii| / dt,
  // here 0.5, 0 and -0.2 per second; U's off-diagonal terms make M non-normal, and the rotation
  // R makes it full, so that the QR steps do not just read U's diagonal (with M = U they would,
  // exactly, whatever the accumulator did wrong off the diagonal)
  const double dt = 0.01;
  Eigen::Matrix3d U;
  U << std::exp(0.5 * dt), 1.0, 0.3, 0, 1.0, 0.5, 0, 0, std::exp(-0.2 * dt);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d M = R * U * R.transpose();
  LyapunovAccumulator acc(3);
  for (int k = 0; k < 200000; ++k) acc.add(M, dt);
  Eigen::VectorXd s = acc.spectrum();
  std::sort(s.data(), s.data() + 3, std::greater<>());
  std::printf("known map: %.6f %.6f %.6f (exact 0.5, 0, -0.2)\n", s[0], s[1], s[2]);
  // The finite-time error: M^k = V D^k V^-1, so a volume's growth over T differs from D's by a
  // factor of at most cond(V) (V: M's unit eigenvectors), and the sum of the i largest estimates
  // from the exact sum by log(cond V) / T; an exponent is a difference of two such sums, within
  // 2 log(cond V) / T, here 2 log(1.09e5) / 2000 s = 1.16e-2 /s (measured 4.3e-3, 3.2e-4,
  // 4.6e-3). An accumulator that did not re-orthonormalise would give 0.5 for all three.
  const double T = acc.elapsed();
  EXPECT_NEAR(T, 2000, 1e-6);
  Eigen::EigenSolver<Eigen::Matrix3d> es(M);
  const Eigen::Matrix3d V = es.eigenvectors().real().colwise().normalized();
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(V).singularValues();
  const double bound = 2 * std::log(sv(0) / sv(2)) / T;
  EXPECT_NEAR(s[0], 0.5, bound);
  EXPECT_NEAR(s[1], 0.0, bound);
  EXPECT_NEAR(s[2], -0.2, bound);
}

TEST(Lyapunov, RotationHasZeroExponents) {
  // an orthogonal map: every exponent is exactly zero
  const double a = 0.3;
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  LyapunovAccumulator acc(2);
  for (int k = 0; k < 1000; ++k) acc.add(R, 0.1);
  EXPECT_LT(acc.spectrum().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Lyapunov, FreeGymnastIsConservative) {
  const Scenario robot = load_robot(testing::model_path("gymnast-grm1.xml"));
  LyapunovOptions o;
  o.duration = 100;
  const LyapunovResult r = lyapunov_spectrum(robot.model.get(), testing::vec({-M_PI, 0.1, 0.2}),
                                             testing::vec({6.683, 0.222, 3.183}), o);
  ASSERT_EQ(r.status, RunStatus::ok);
  Eigen::VectorXd s = r.spectrum;
  std::sort(s.data(), s.data() + s.size(), std::greater<>());
  std::printf("free GRM-I (Table 2 case I start), 100 s: %.4f %.4f %.4f %.4f %.4f %.4f, sum %.2e\n",
              s[0], s[1], s[2], s[3], s[4], s[5], s.sum());
  // volume is conserved: the sum is log det of the flow over time; RK4's per-step
  // volume error (~(omega h)^5) and the centred differences leave < 1e-3 per second
  // (measured: |sum| <= 8.2e-4 over T = 30..400 s, 4.0e-4 at 100 s)
  EXPECT_LT(std::abs(s.sum()), 1e-3);
  // What a finite-time estimate can show of the conservative pairing: lambda_i + lambda_(7-i)
  // and the two exponents of the flow and energy directions (the middle ones) vanish like C / T.
  // Measured on this start (gymsim lyapunov ... --duration 400 --history): T |pair sum| <= 4.34
  // and T |middle| <= 3.75 over T = 20..100 s (4.94 over 10..400 s), while the estimates
  // themselves are up to 0.36 /s; the bound is C = 6. A damping of 0.1 /s (pair sums -> -0.1)
  // exceeds it from T = 60 s. A 100 s estimate cannot show more: in that history T lambda_1
  // itself stays between 2.6 and 8.8 over 10..400 s (6.8 at 400 s), so chaos is not asserted.
  constexpr double kC = 6;
  ASSERT_FALSE(r.history.empty());
  for (size_t k = 0; k < r.history.size(); ++k) {
    const double T = r.history_t[k];
    if (T < 20) continue;
    Eigen::VectorXd h = r.history[k];
    std::sort(h.data(), h.data() + h.size(), std::greater<>());
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(T * std::abs(h[i] + h[5 - i]), kC) << "T = " << T << " " << i;
    EXPECT_LT(T * std::max(std::abs(h[2]), std::abs(h[3])), kC) << "T = " << T;
  }
  EXPECT_NEAR(r.history_t.back(), 100, 1e-6);
  // the estimates at 100 s, as the README's tour prints them (docs/figures.md)
  testing::expect_figure("lyap.100.largest", {s[0]});
  testing::expect_figure("lyap.100", {s[0], s[1], s[2], s[3], s[4], s[5]});
}

}  // namespace
}  // namespace gymsim
