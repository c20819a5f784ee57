// place_poles() (SLICOT SB01BD) on random controllable systems, uncontrollable systems and bad
// requests; match_spectra() on small examples.
#include "controllers/pole_placement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using cd = std::complex<double>;

using testing::randn;

// n poles inside the unit disk: n/2 or fewer complex pairs, the rest real, pairwise at least
// 0.05 apart (distinct, so each eigenvalue of A + BK is simple and well defined).
Eigen::VectorXcd random_poles(std::mt19937& rng, Eigen::Index n, int pairs) {
  std::uniform_real_distribution<double> radius(0.1, 0.95), angle(0.2, 2.9), real(-0.9, 0.9);
  Eigen::VectorXcd p(n);
  auto far = [&](cd z, Eigen::Index k) {
    for (Eigen::Index j = 0; j < k; ++j)
      if (std::abs(p[j] - z) < 0.05) return false;
    return true;
  };
  Eigen::Index k = 0;
  for (int i = 0; i < pairs; ++i) {
    cd z;
    do z = std::polar(radius(rng), angle(rng));
    while (!far(z, k) || !far(std::conj(z), k));
    p[k++] = z;
    p[k++] = std::conj(z);
  }
  while (k < n) {
    cd z;
    do z = cd(real(rng), 0.0);
    while (!far(z, k));
    p[k++] = z;
  }
  // Shuffle, so that pairs need not be adjacent in the request.
  for (Eigen::Index i = n - 1; i > 0; --i) {
    std::uniform_int_distribution<Eigen::Index> pick(0, i);
    std::swap(p[i], p[pick(rng)]);
  }
  return p;
}

Eigen::VectorXcd eig(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
}

TEST(PolePlacement, RandomControllableSystems) {
  std::mt19937 rng(20240611);
  int cases = 0;
  for (Eigen::Index n = 4; n <= 6; ++n) {
    for (Eigen::Index m = 1; m <= 3; ++m) {
      for (int trial = 0; trial < 10; ++trial, ++cases) {
        const Eigen::MatrixXd A = randn(rng, n, n), B = randn(rng, n, m);
        const int pairs = trial % (static_cast<int>(n) / 2 + 1);  // 0 .. n/2 complex pairs
        const Eigen::VectorXcd poles = random_poles(rng, n, pairs);
        PolePlacementReport report;
        const Eigen::MatrixXd K = place_poles(A, B, poles, &report);
        ASSERT_EQ(K.rows(), m);
        ASSERT_EQ(K.cols(), n);
        const Eigen::VectorXcd achieved = eig(A + B * K);
        // 1e-8: the accuracy place_poles() promises (eigenvalues are simple, 0.05 apart).
        EXPECT_LT(spectrum_distance(achieved, poles), 1e-8)
            << "n " << n << " m " << m << " trial " << trial << " |K| " << K.norm();
        EXPECT_EQ(report.num_assigned, n);
        EXPECT_EQ(report.num_uncontrollable, 0);
        EXPECT_EQ(report.uncontrollable.size(), 0);
        EXPECT_EQ(report.unassigned.size(), 0);
        // 1e-8: same promise, as seen through the report.
        EXPECT_LT(report.max_distance, 1e-8);
        // 1e-12: the report's requested set is the request, reordered (conjugates snapped).
        EXPECT_LT(spectrum_distance(report.requested, poles), 1e-12);
      }
    }
  }
  EXPECT_EQ(cases, 90);
}

TEST(PolePlacement, MovesZeroAndUnitEigenvalues) {
  // ALPHA = 0 must leave nothing fixed: eigenvalues 0 (the q1 mode), 1 (the family mode) and
  // a large one are all moved.
  std::mt19937 rng(7);
  const Eigen::Index n = 5;
  const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n) + 0.3 * randn(rng, n, n);
  Eigen::VectorXd d(n);
  d << 0.0, 1.0, 3.0, -0.5, 0.2;
  const Eigen::MatrixXd A = T * d.asDiagonal() * T.inverse();
  const Eigen::MatrixXd B = randn(rng, n, 2);
  Eigen::VectorXcd poles(n);
  poles << cd(0.5, 0.1), cd(0.5, -0.1), 0.3, -0.2, 0.7;
  PolePlacementReport report;
  const Eigen::MatrixXd K = place_poles(A, B, poles, &report);
  // 1e-8: place_poles()'s accuracy promise.
  EXPECT_LT(spectrum_distance(eig(A + B * K), poles), 1e-8);
  EXPECT_EQ(report.num_assigned, n);
}

TEST(PolePlacement, UncontrollableModesAreReported) {
  // A = [[A11, A12], [0, A22]], B = [B1; 0]: the 2 eigenvalues of A22 cannot be moved.
  std::mt19937 rng(99);
  const Eigen::Index n1 = 4, n2 = 2, n = n1 + n2, m = 2;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, m);
  A.topLeftCorner(n1, n1) = randn(rng, n1, n1);
  A.topRightCorner(n1, n2) = randn(rng, n1, n2);
  Eigen::MatrixXd A22(n2, n2);
  A22 << 1.2, 0.3, -0.4, 0.9;  // eigenvalues 1.05 ± 0.3122i
  A.bottomRightCorner(n2, n2) = A22;
  B.topRows(n1) = randn(rng, n1, m);
  Eigen::VectorXcd poles(n);
  poles << cd(0.5, 0.2), cd(0.5, -0.2), 0.1, 0.2, 0.3, 0.4;

  try {
    place_poles(A, B, poles);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("2 of 6 modes are uncontrollable"), std::string::npos) << what;
    EXPECT_NE(what.find("1.05"), std::string::npos) << what;  // names the eigenvalues
  }

  PolePlacementOptions accept;
  accept.allow_uncontrollable = true;
  PolePlacementReport report;
  const Eigen::MatrixXd K = place_poles(A, B, poles, accept, &report);
  EXPECT_EQ(report.num_uncontrollable, 2);
  EXPECT_EQ(report.num_assigned, 4);
  EXPECT_EQ(report.unassigned.size(), 2);
  // 1e-10: the uncontrollable block is exactly decoupled; only rounding separates them.
  EXPECT_LT(spectrum_distance(report.uncontrollable, eig(A22)), 1e-10);
  Eigen::VectorXcd expected(n);
  expected << report.assigned, eig(A22);
  // 1e-8: place_poles()'s accuracy promise for the assigned part.
  EXPECT_LT(spectrum_distance(eig(A + B * K), expected), 1e-8);
  // The assigned poles are taken from the request.
  for (Eigen::Index i = 0; i < report.assigned.size(); ++i) {
    double nearest = 1e300;
    for (Eigen::Index j = 0; j < n; ++j)
      nearest = std::min(nearest, std::abs(report.assigned[i] - poles[j]));
    EXPECT_LT(nearest, 1e-12);  // 1e-12: copied, not computed
  }
}

TEST(PolePlacement, ZeroInputIsUncontrollable) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3) * 0.5;
  const Eigen::MatrixXd B = Eigen::MatrixXd::Zero(3, 1);
  const Eigen::VectorXcd poles = Eigen::VectorXcd::Constant(3, 0.1);
  try {
    place_poles(A, B, poles);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3 of 3 modes are uncontrollable"), std::string::npos)
        << e.what();
  }
}

TEST(PolePlacement, RejectsBadRequests) {
  std::mt19937 rng(3);
  const Eigen::MatrixXd A = randn(rng, 4, 4), B = randn(rng, 4, 2);
  Eigen::VectorXcd unpaired(4);
  unpaired << cd(0.5, 0.1), cd(0.5, 0.1), 0.2, 0.3;  // no conjugates
  EXPECT_THROW(place_poles(A, B, unpaired), std::invalid_argument);
  Eigen::VectorXcd lone(4);
  lone << cd(0.5, 0.1), 0.1, 0.2, 0.3;
  EXPECT_THROW(place_poles(A, B, lone), std::invalid_argument);
  EXPECT_THROW(place_poles(A, B, Eigen::VectorXcd::Constant(3, 0.1)), std::invalid_argument);
  EXPECT_THROW(place_poles(randn(rng, 4, 3), B, Eigen::VectorXcd::Constant(4, 0.1)),
               std::invalid_argument);
  EXPECT_THROW(place_poles(A, randn(rng, 3, 2), Eigen::VectorXcd::Constant(4, 0.1)),
               std::invalid_argument);
  Eigen::MatrixXd bad = A;
  bad(1, 2) = std::nan("");
  EXPECT_THROW(place_poles(bad, B, Eigen::VectorXcd::Constant(4, 0.1)), std::invalid_argument);
  PolePlacementOptions options;
  options.relative_tolerance = -1;
  EXPECT_THROW(options.validate(), std::invalid_argument);
}

TEST(PolePlacement, MatchSpectraIsOptimal) {
  // Greedy nearest-first pairs 1 with 0.9 and leaves 0 with 1.8 (max 1.8); the bottleneck
  // optimum pairs 0 with 0.9 and 1 with 1.8 (max 0.9).
  Eigen::VectorXcd a(2), b(2);
  a << 0.0, 1.0;
  b << 0.9, 1.8;
  EXPECT_EQ(match_spectra(a, b), (std::vector<int>{0, 1}));
  EXPECT_DOUBLE_EQ(spectrum_distance(a, b), 0.9);
  EXPECT_DOUBLE_EQ(spectrum_distance(b, a), 0.9);
  EXPECT_THROW(match_spectra(a, Eigen::VectorXcd(3)), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
