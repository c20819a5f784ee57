// DDFC design (paper 1 eq. 24-27, 37) on random plain matrices: the closed-loop spectrum of
// eq. (26) for eq. (27) and for the corrected design (docs/ddfc.md), and the splitting
// of the family mode.
#include "controllers/ddfc.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "controllers/pole_placement.h"

#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using cd = std::complex<double>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

using testing::randn;

// A random plant with A = 0.8 G / sqrt(n), G standard normal (spectral radius ~0.8 by the
// circular law), redrawn until I − A and I + A have smallest singular value > 0.2.
struct Plant {
  Eigen::MatrixXd A, B;
};
Plant random_plant(std::mt19937& rng, Eigen::Index n, Eigen::Index m) {
  for (;;) {
    Plant p{0.8 / std::sqrt(static_cast<double>(n)) * randn(rng, n, n), randn(rng, n, m)};
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    if ((I - p.A).jacobiSvd().singularValues().minCoeff() > 0.2 &&
        (I + p.A).jacobiSvd().singularValues().minCoeff() > 0.2)
      return p;
  }
}

// n distinct poles in the unit disk (pairwise >= 0.1 apart, |z| in [0.2, 0.9]), `pairs`
// complex-conjugate pairs, the rest real.
Eigen::VectorXcd random_poles(std::mt19937& rng, Eigen::Index n, int pairs) {
  std::uniform_real_distribution<double> radius(0.2, 0.9), angle(0.3, 2.8), real(0.2, 0.9);
  std::uniform_int_distribution<int> sign(0, 1);
  Eigen::VectorXcd p(n);
  auto far = [&](cd z, Eigen::Index k) {
    for (Eigen::Index j = 0; j < k; ++j)
      if (std::abs(p[j] - z) < 0.1) return false;
    return std::abs(z.imag()) == 0.0 || std::abs(z.imag()) > 0.05;
  };
  Eigen::Index k = 0;
  for (int i = 0; i < pairs; ++i) {
    cd z;
    do z = std::polar(radius(rng), angle(rng));
    while (!far(z, k));
    p[k++] = z;
    p[k++] = std::conj(z);
  }
  while (k < n) {
    cd z;
    do z = cd(sign(rng) ? real(rng) : -real(rng), 0.0);
    while (!far(z, k));
    p[k++] = z;
  }
  return p;
}

Eigen::VectorXcd eig(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
}

// det(zI − M) through LU (backward stable; well conditioned for z away from eig(M)).
cd char_poly(const Eigen::MatrixXd& M, cd z) {
  const Eigen::Index n = M.rows();
  const Eigen::MatrixXcd Z = z * Eigen::MatrixXcd::Identity(n, n) - M.cast<cd>();
  return Z.partialPivLu().determinant();
}

// The expected spectrum poles ∪ {0 (zeros times)}.
Eigen::VectorXcd with_zeros(const Eigen::VectorXcd& poles, Eigen::Index zeros) {
  Eigen::VectorXcd v(poles.size() + zeros);
  v << poles, Eigen::VectorXcd::Zero(zeros);
  return v;
}

// Largest error on the nonzero (first n) and zero (rest) part of `expected`, matched
// optimally to `achieved`.
std::pair<double, double> split_errors(const Eigen::VectorXcd& expected,
                                       const Eigen::VectorXcd& achieved, Eigen::Index n) {
  const std::vector<int> perm = match_spectra(expected, achieved);
  double poles = 0, zeros = 0;
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    const double d = std::abs(expected[i] - achieved[perm[static_cast<std::size_t>(i)]]);
    (i < n ? poles : zeros) = std::max(i < n ? poles : zeros, d);
  }
  return {poles, zeros};
}

// ---------------------------------------------------------------------------------------
// The corrected design: eig(A_c) = eig(A + BK) ∪ {0 (2n times)} for mu = 1 and mu = -1.

TEST(Ddfc, GeneralDesignSpectrumForBothSigns) {
  std::mt19937 rng(314159);
  int cases = 0;
  for (double mu : {1.0, -1.0}) {
    for (Eigen::Index n = 3; n <= 6; ++n) {
      for (Eigen::Index m = 1; m <= 2; ++m) {
        for (int trial = 0; trial < 5; ++trial, ++cases) {
          const Plant P = random_plant(rng, n, m);
          const Eigen::VectorXcd poles = random_poles(rng, n, trial % (int(n) / 2 + 1));
          const Eigen::MatrixXd K = place_poles(P.A, P.B, poles);
          const DdfcCompensator c = ddfc_general(P.A, P.B, K, mu);
          const Eigen::MatrixXd Ac = ddfc_closed_loop(P.A, P.B, c);
          ASSERT_EQ(Ac.rows(), 3 * n);
          const double scale = std::max(1.0, Ac.norm());

          // Characteristic polynomial: det(zI − A_c) = z^{2n} det(zI − A − BK) on |z| = 2,
          // where both determinants are far from zero and LU gives them to ~n eps cond.
          for (int k = 0; k < 8; ++k) {
            const cd z = std::polar(2.0, 2.0 * M_PI * (k + 0.3) / 8.0);
            const cd lhs = char_poly(Ac, z);
            const cd rhs = std::pow(z, 2.0 * double(n)) * char_poly(P.A + P.B * K, z);
            // 1e-11: relative rounding of two LU determinants of size <= 18 (seen: 1e-13).
            EXPECT_LT(std::abs(lhs - rhs), 1e-11 * std::abs(rhs)) << "mu " << mu << " n " << n;
          }

          // Eigenvalues. The placed poles are simple: error ~ cond · eps · |A_c|. The zero
          // eigenvalue (multiplicity 2n) has rank(BK) <= m Jordan blocks of size 2 (ker A_c²
          // has dimension 2n), so computed zeros scatter like sqrt(eps · |A_c|).
          const auto [pole_error, zero_error] = split_errors(with_zeros(poles, 2 * n), eig(Ac), n);
          // 1e-9: simple, 0.1-separated poles; cond · eps · |A_c| stays below ~1e-11 here.
          EXPECT_LT(pole_error, 1e-9) << "mu " << mu << " n " << n << " m " << m;
          // 100 sqrt(eps |A_c|) (~3e-6 at |A_c| = 100): the square-root law with margin.
          EXPECT_LT(zero_error, 100.0 * std::sqrt(kEps * scale))
              << "mu " << mu << " n " << n << " m " << m;
          EXPECT_TRUE(is_schur(Ac));
        }
      }
    }
  }
  EXPECT_EQ(cases, 80);
}

TEST(Ddfc, GeneralDesignBlockTriangularUnderQ) {
  // Q of eq. (28) (Q = Q⁻¹): Q A_c Q = [[A + BK, 0, −BK], [I, 0, 0], [0, 0, 0]] exactly in
  // exact arithmetic, for either sign of mu.
  std::mt19937 rng(2718);
  const Eigen::Index n = 5, m = 2;
  const Plant P = random_plant(rng, n, m);
  const Eigen::MatrixXd K = randn(rng, m, n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S = (I - P.A).inverse();
  Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3 * n, 3 * n);
  Q.block(2 * n, 0, n, n) = S;
  Q.block(2 * n, n, n, n) = -P.A * S;
  Q.block(2 * n, 2 * n, n, n) = -I;
  // 1e-14: Q² = I involves one product with S, a rounding-level identity.
  EXPECT_LT((Q * Q - Eigen::MatrixXd::Identity(3 * n, 3 * n)).norm(), 1e-14 * S.norm() * 10);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  expected.block(0, 0, n, n) = P.A + P.B * K;
  expected.block(0, 2 * n, n, n) = -P.B * K;
  expected.block(n, 0, n, n) = I;
  for (double mu : {1.0, -1.0}) {
    const Eigen::MatrixXd T = Q * ddfc_closed_loop(P.A, P.B, ddfc_general(P.A, P.B, K, mu)) * Q;
    // 1e-12 relative: a few products of O(1)-conditioned matrices.
    EXPECT_LT((T - expected).norm(), 1e-12 * std::max(1.0, expected.norm())) << "mu " << mu;
  }
}

TEST(Ddfc, GeneralDesignDoesNotDependOnMu) {
  // mu D̂ = −KAS and mu B̂ = −SBKAS for both signs: A_c is the same, and equals eq. (27)
  // with mu = 1.
  std::mt19937 rng(1618);
  const Plant P = random_plant(rng, 4, 2);
  const Eigen::MatrixXd K = randn(rng, 2, 4);
  const Eigen::MatrixXd plus = ddfc_closed_loop(P.A, P.B, ddfc_general(P.A, P.B, K, 1.0));
  const Eigen::MatrixXd minus = ddfc_closed_loop(P.A, P.B, ddfc_general(P.A, P.B, K, -1.0));
  const Eigen::MatrixXd paper = ddfc_closed_loop(P.A, P.B, ddfc_paper(P.A, P.B, K, 1.0));
  // 1e-14 relative: the same floating-point products up to a sign flip.
  EXPECT_LT((plus - minus).norm(), 1e-14 * plus.norm());
  EXPECT_LT((plus - paper).norm(), 1e-14 * plus.norm());
  const DdfcCompensator c = ddfc_general(P.A, P.B, K, -1.0);
  EXPECT_EQ(c.mu, -1.0);
  // 1e-14 relative: D̂ flips sign with mu.
  EXPECT_LT((c.Dhat + ddfc_general(P.A, P.B, K, 1.0).Dhat).norm(), 1e-14 * c.Dhat.norm());
}

// ---------------------------------------------------------------------------------------
// Eq. (27) with K from eq. (37).

TEST(Ddfc, PaperDesignMuPlusOne) {
  std::mt19937 rng(4242);
  for (Eigen::Index n = 3; n <= 6; ++n) {
    const Eigen::Index m = 1 + n % 2;
    const Plant P = random_plant(rng, n, m);
    const Eigen::VectorXcd poles = random_poles(rng, n, 1);
    const Eigen::MatrixXd Khat = place_poles(P.A, P.B, poles);
    const Eigen::MatrixXd K = ddfc_paper_gain(P.A, P.B, poles, 1.0);
    // 1e-12 relative: eq. (37) with mu = 1 is K = K̂ (I − A)(I − A)⁻¹ = K̂.
    EXPECT_LT((K - Khat).norm(), 1e-12 * Khat.norm());
    const Eigen::MatrixXd Ac = ddfc_closed_loop(P.A, P.B, ddfc_paper(P.A, P.B, K, 1.0));
    const auto [pole_error, zero_error] = split_errors(with_zeros(poles, 2 * n), eig(Ac), n);
    // Same tolerances and reasons as GeneralDesignSpectrumForBothSigns.
    EXPECT_LT(pole_error, 1e-9) << "n " << n;
    EXPECT_LT(zero_error, 100.0 * std::sqrt(kEps * std::max(1.0, Ac.norm()))) << "n " << n;
    // 1e-8: place_poles()'s promise, seen through Theorem 1's matrix (= A + BK̂ for mu = 1).
    EXPECT_LT(spectrum_distance(eig(theorem1_matrix(P.A, P.B, K, 1.0)), poles), 1e-8);
  }
}

TEST(Ddfc, PaperDesignMuMinusOneBreaksTheorem1) {
  // Theorem 1 promises eig(A_c) = eig(A + BK(I − μA)(I − A)⁻¹) ∪ {0}. For mu = −1 and K from
  // eq. (37) that matrix is Schur (it is A + BK̂), yet A_c is unstable: the (1,2) block of
  // Q A_c Q is −2BKAS, not 0.
  std::mt19937 rng(8);
  const Eigen::Index n = 4, m = 2;
  const Plant P = random_plant(rng, n, m);
  Eigen::VectorXcd poles(n);
  poles << cd(0.5, 0.2), cd(0.5, -0.2), 0.3, -0.4;
  const Eigen::MatrixXd K = ddfc_paper_gain(P.A, P.B, poles, -1.0);
  const Eigen::MatrixXd M1 = theorem1_matrix(P.A, P.B, K, -1.0);
  // 1e-8: place_poles()'s promise (M1 = A + BK̂).
  EXPECT_LT(spectrum_distance(eig(M1), poles), 1e-8);
  EXPECT_TRUE(is_schur(M1, 0.4));
  const Eigen::MatrixXd Ac = ddfc_closed_loop(P.A, P.B, ddfc_paper(P.A, P.B, K, -1.0));
  const double rho = spectral_radius(Ac);
  EXPECT_GT(rho, 1.0);
  EXPECT_FALSE(is_schur(Ac));
  // 0.1: the promised spectrum is missed by far more than rounding.
  EXPECT_GT(spectrum_distance(eig(Ac), with_zeros(poles, 2 * n)), 0.1);

  // What the spectrum is instead: {0 (n)} ∪ eig([[M1, M2], [I, 0]]), M2 = −2BKAS.
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd S = (I - P.A).inverse();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  C.topLeftCorner(n, n) = M1;
  C.topRightCorner(n, n) = -2.0 * P.B * K * P.A * S;
  C.bottomLeftCorner(n, n) = I;
  Eigen::VectorXcd predicted(3 * n);
  predicted << eig(C), Eigen::VectorXcd::Zero(n);
  // sqrt(eps)·|A_c| scale: the zero eigenvalues are again defective (see above).
  EXPECT_LT(spectrum_distance(eig(Ac), predicted), 100.0 * std::sqrt(kEps * Ac.norm()) * rho);
}

TEST(Ddfc, PaperDesignMuMinusOneUsuallyUnstable) {
  // Not a corner case: on random plants with the same construction it fails almost always.
  std::mt19937 rng(77);
  int unstable = 0, total = 0;
  for (int trial = 0; trial < 40; ++trial, ++total) {
    const Eigen::Index n = 3 + trial % 4, m = 1 + trial % 2;
    const Plant P = random_plant(rng, n, m);
    const Eigen::VectorXcd poles = random_poles(rng, n, 1);
    const Eigen::MatrixXd K = ddfc_paper_gain(P.A, P.B, poles, -1.0);
    if (!is_schur(ddfc_closed_loop(P.A, P.B, ddfc_paper(P.A, P.B, K, -1.0)))) ++unstable;
  }
  EXPECT_GE(unstable, total / 2) << unstable << " of " << total << " unstable";
}

TEST(Ddfc, RejectsBadInput) {
  std::mt19937 rng(5);
  const Plant P = random_plant(rng, 3, 1);
  const Eigen::MatrixXd K = randn(rng, 1, 3);
  EXPECT_THROW(ddfc_general(P.A, P.B, K, 0.0), std::invalid_argument);
  EXPECT_THROW(ddfc_general(P.A, P.B, randn(rng, 2, 3), 1.0), std::invalid_argument);
  EXPECT_THROW(ddfc_paper(P.A, randn(rng, 2, 1), K, 1.0), std::invalid_argument);
  // I − A singular (an eigenvalue exactly 1).
  const Eigen::MatrixXd A1 = Eigen::Vector3d(1.0, 0.2, 0.3).asDiagonal();
  EXPECT_THROW(ddfc_general(A1, P.B, K, 1.0), std::invalid_argument);
  EXPECT_THROW(ddfc_paper_gain(A1, P.B, Eigen::VectorXcd::Constant(3, 0.1), 1.0),
               std::invalid_argument);
  // I + A singular for mu = −1 (an eigenvalue −1).
  const Eigen::MatrixXd Am = Eigen::Vector3d(-1.0, 0.2, 0.3).asDiagonal();
  Eigen::VectorXcd poles(3);
  poles << 0.1, 0.2, 0.3;
  EXPECT_THROW(ddfc_paper_gain(Am, Eigen::Vector3d(1, 1, 1), poles, -1.0), std::invalid_argument);
  DdfcCompensator c = ddfc_general(P.A, P.B, K, 1.0);
  c.Bhat.resize(2, 3);
  EXPECT_THROW(ddfc_closed_loop(P.A, P.B, c), std::invalid_argument);
  EXPECT_THROW(spectral_radius(randn(rng, 2, 3)), std::invalid_argument);
}

TEST(Ddfc, IsSchur) {
  Eigen::Matrix2d M;
  M << 0.5, 10.0, 0.0, -0.9;                    // eigenvalues 0.5, −0.9 (non-normal)
  EXPECT_NEAR(spectral_radius(M), 0.9, 1e-14);  // 1e-14: triangular, exact eigenvalues
  EXPECT_TRUE(is_schur(M));
  EXPECT_TRUE(is_schur(M, 0.05));
  EXPECT_FALSE(is_schur(M, 0.2));
  M(1, 1) = 1.0;
  EXPECT_FALSE(is_schur(M));
}

// ---------------------------------------------------------------------------------------
// The family mode (docs/ddfc.md).

TEST(Ddfc, SplitFamilyMode) {
  std::mt19937 rng(1234);
  for (Eigen::Index n = 3; n <= 6; ++n) {
    const Eigen::Index m = 2;
    // A = T blockdiag(1, others) T⁻¹ with a real 2x2 block for a complex pair.
    Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXcd others(n - 1);
    D(0, 0) = 1.0;
    D(1, 1) = 1.9;  // hyperbolic, like GRM-I case II (1.96)
    others[0] = 1.9;
    D(2, 2) = 0.0;  // like the q1 mode
    others[1] = 0.0;
    if (n >= 5) {
      D.block(3, 3, 2, 2) << 0.6, 0.5, -0.5, 0.6;  // 0.6 ± 0.5i
      others[2] = cd(0.6, 0.5);
      others[3] = cd(0.6, -0.5);
    }
    for (Eigen::Index i = (n >= 5 ? 5 : 3); i < n; ++i) {
      D(i, i) = -0.7;
      others[i - 1] = -0.7;
    }
    const Eigen::MatrixXd T = Eigen::MatrixXd::Identity(n, n) + 0.4 * randn(rng, n, n);
    const Eigen::MatrixXd A = T * D * T.inverse();
    const Eigen::MatrixXd B = randn(rng, n, m);

    const FamilySplit s = split_family_mode(A, B);
    const double tol = 1e-10 * T.norm() * T.inverse().norm();  // rounding through T, T⁻¹
    EXPECT_NEAR(s.eigenvalue, 1.0, tol);
    ASSERT_EQ(s.V.rows(), n);
    ASSERT_EQ(s.V.cols(), n - 1);
    ASSERT_EQ(s.Ar.rows(), n - 1);
    ASSERT_EQ(s.Br.rows(), n - 1);
    ASSERT_EQ(s.Br.cols(), m);
    const Eigen::MatrixXd I1 = Eigen::MatrixXd::Identity(n - 1, n - 1);
    // Eigenvectors, projector identities and invariance, all at the rounding level `tol`.
    EXPECT_LT((A * s.right - s.eigenvalue * s.right).norm(), tol);
    EXPECT_LT((s.left.transpose() * A - s.eigenvalue * s.left.transpose()).norm(),
              tol * s.left.norm());
    EXPECT_NEAR(s.left.dot(s.right), 1.0, 1e-14);  // 1e-14: normalised that way
    EXPECT_LT((s.Wt * s.V - I1).norm(), tol);
    EXPECT_LT((s.Wt * s.right).norm(), tol);
    EXPECT_LT((s.V.transpose() * s.V - I1).norm(), 1e-14);  // orthonormal by construction
    EXPECT_LT((A * s.V - s.V * s.Ar).norm(), tol * A.norm());
    EXPECT_LT((s.Br - s.Wt * B).norm(), 1e-14 * B.norm());  // the same product
    // The reduced matrix has the other eigenvalues (well separated, cond <~ |T||T⁻¹|).
    EXPECT_LT(spectrum_distance(eig(s.Ar), others), 1e3 * tol) << "n " << n;

    // A reduced design lifts back: eig(A + B Kr Wt) = {1} ∪ eig(Ar + Br Kr).
    const Eigen::VectorXcd poles = random_poles(rng, n - 1, 1);
    const Eigen::MatrixXd Kr = place_poles(s.Ar, s.Br, poles);
    const Eigen::MatrixXd K = s.lift_gain(Kr);
    Eigen::VectorXcd expected(n);
    expected << poles, cd(1.0, 0.0);
    // 1e-7: place_poles()'s 1e-8 promise, degraded by the basis change (cond(T) <~ 10).
    EXPECT_LT(spectrum_distance(eig(A + B * K), expected), 1e-7) << "n " << n;
    // 1e-14: reduce() is the same product as Wt x.
    const Eigen::VectorXd x = randn(rng, n, 1);
    EXPECT_LT((s.reduce(x) - s.Wt * x).norm(), 1e-14 * x.norm() * s.Wt.norm());
  }
}

TEST(Ddfc, SplitFamilyModeRejects) {
  // Complex nearest eigenvalue.
  Eigen::Matrix3d A;
  A << 0.9, 0.3, 0.0, -0.3, 0.9, 0.0, 0.0, 0.0, 0.2;
  EXPECT_THROW(split_family_mode(A, Eigen::Vector3d(1, 0, 0)), std::runtime_error);
  // A repeated eigenvalue 1 (not simple).
  const Eigen::Matrix3d R = Eigen::Vector3d(1.0, 1.0, 0.3).asDiagonal();
  EXPECT_THROW(split_family_mode(R, Eigen::Vector3d(1, 0, 0)), std::runtime_error);
  EXPECT_THROW(split_family_mode(R, Eigen::MatrixXd::Ones(2, 1)), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
