#pragma once

// Dynamic delayed feedback control (DDFC), paper 1 §4.2.2, on plain matrices:
//
//   x̂(k+1) = Â x̂(k) + B̂ y(k),   u(k) = Ĉ x̂(k) + D̂ y(k),   y(k) = μ (x(k) − x(k−1))   (24)
//
// for the section map x(k+1) = A x(k) + B u(k) (16). Eigen only; no MuJoCo here.
//
// What is true (derived and checked numerically in tests/ddfc_test.cc). With S = (I − A)⁻¹
// and Q of eq. (28) (Q = Q⁻¹), i.e. the coordinates (x, x_prev, e), e = S(x − A x_prev) − x̂:
//
//   Q A_c Q = [ A + BĈS + μBD̂    −BĈAS − μBD̂    −BĈ    ]
//             [ I                 0               0      ]
//             [ μ(SBD̂ − B̂)       −μ(SBD̂ − B̂)    SBĈ − Â ]   (for Â = SBĈ; otherwise the
//                                                             third row has more terms)
//
// The third row vanishes iff Â = SBĈ (32) and B̂ = SBD̂ (34), for any μ. The (1,2) block
// vanishes iff μBD̂ = −BĈAS. Then, with Ĉ = K, (1,1) = A + BK(I − A)S = A + BK and
//
//   eig(A_c) = eig(A + BK) ∪ {0 (2n times)}.
//
// Eq. (27) takes D̂ = −KAS (35), which satisfies this only for μ = 1. For μ = −1 the (1,2)
// block is −2BKAS ≠ 0: eig(A_c) = {0 (n times)} ∪ {λ : det(λ²I − λM₁ − M₂) = 0} with
// M₁ = A + BK(I + A)S, M₂ = −2BKAS, not eig(M₁) as Theorem 1 states; it can be unstable
// although M₁ is Schur (docs/ddfc.md). ddfc_general() uses D̂ = −μ⁻¹KAS (= −μKAS for
// μ = ±1), B̂ = SBD̂. Note μD̂ = −KAS and μB̂ = −SBKAS do not depend on μ: the general
// controller produces the same u(k) from the same x(k), x(k−1) for either sign, and equals
// eq. (27) with μ = 1. So μ is no design freedom there; place the poles of A + BK directly.

#include <Eigen/Dense>

namespace gymsim {

// The dynamic compensator of eq. (24) (n̂ = rows of Â; the paper uses n̂ = n).
struct DdfcCompensator {
  Eigen::MatrixXd Ahat;  // n̂ x n̂
  Eigen::MatrixXd Bhat;  // n̂ x n
  Eigen::MatrixXd Chat;  // m x n̂
  Eigen::MatrixXd Dhat;  // m x n
  // the sign of the delayed difference, y(k) = mu (x(k) − x(k−1)); the paper uses ±1
  double mu = 1.0;

  // Throws std::invalid_argument unless the sizes fit a plant with n states and m inputs,
  // all entries are finite and mu is finite and nonzero.
  void validate(Eigen::Index n, Eigen::Index m) const;
};

// A_c of eq. (26), the closed loop of (16) and (24) in x_c = (x(k), x(k−1), x̂(k)):
//   [[A + μBD̂, −μBD̂, BĈ], [I, 0, 0], [μB̂, −μB̂, Â]], size 2n + n̂.
Eigen::MatrixXd ddfc_closed_loop(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const DdfcCompensator& controller);

// eig(A_c), A_c from ddfc_closed_loop() (unsorted, 2n + n̂ values).
Eigen::VectorXcd ddfc_spectrum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const DdfcCompensator& controller);

// Spectral radius max |eig(M)| of a square matrix (0 for an empty one).
double spectral_radius(const Eigen::MatrixXd& M);

// True iff spectral_radius(M) < 1 − margin (discrete-time asymptotic stability).
bool is_schur(const Eigen::MatrixXd& M, double margin = 0.0);

// Eq. (27) as printed: Â = SBK, B̂ = −SBKAS, Ĉ = K, D̂ = −KAS, S = (I − A)⁻¹; mu is stored.
// Gives eig(A_c) = eig(A + BK) ∪ {0} only for mu = 1 (see the note at the top).
// Throws std::invalid_argument on bad sizes or if I − A is numerically singular.
DdfcCompensator ddfc_paper(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& K, double mu);

// Eq. (37): K = K̂ (I − A)(I − μA)⁻¹ with K̂ = place_poles(A, B, poles), so that
// eig(A + BK(I − μA)(I − A)⁻¹) = poles (Theorem 1's matrix, theorem1_matrix()).
// Throws std::invalid_argument if I − A or I − μA is numerically singular; see place_poles()
// for the pole-placement errors.
Eigen::MatrixXd ddfc_paper_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::VectorXcd& poles, double mu);

// Theorem 1's matrix A + BK(I − μA)(I − A)⁻¹ (its spectrum is what the paper promises).
Eigen::MatrixXd theorem1_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& K, double mu);

// The corrected design: Â = SBK, B̂ = SBD̂, Ĉ = K, D̂ = −μ⁻¹KAS, giving
// eig(A_c) = eig(A + BK) ∪ {0 (2n times)} for every nonzero mu. Use K = place_poles(A, B, poles).
// Throws std::invalid_argument on bad sizes, mu = 0 or numerically singular I − A.
DdfcCompensator ddfc_general(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& K, double mu);

// The splitting of the family mode (docs/ddfc.md). A has a simple real eigenvalue λ (the one
// nearest to `near`, e.g. the family direction of a conservative system's Poincaré map, λ ≈ 1).
// Coordinates x = v s + V r with s = wᵀx, r = Wt x decouple the map:
//   s(k+1) = λ s(k) + wᵀB u(k),   r(k+1) = Ar r(k) + Br u(k),
// so eig(Ar) = eig(A) without λ, and a gain Kr on r (u = Kr Wt x) gives
// eig(A + B Kr Wt) = {λ} ∪ eig(Ar + Br Kr).
struct FamilySplit {
  double eigenvalue = 0.0;      // λ (real, simple)
  Eigen::VectorXd right;        // v: A v = λ v, |v| = 1
  Eigen::VectorXd left;         // w: wᵀA = λ wᵀ, wᵀv = 1
  Eigen::MatrixXd V;            // n x (n−1), orthonormal basis of ker wᵀ, the A-invariant
                                // complement (span of the other (generalised) eigenvectors)
  Eigen::MatrixXd Wt;           // (n−1) x n, Wt = Vᵀ(I − v wᵀ): Wt V = I, Wt v = 0
  Eigen::MatrixXd Ar;           // Wt A V = Vᵀ A V; A V = V Ar
  Eigen::MatrixXd Br;           // Wt B
  Eigen::RowVectorXd b_family;  // wᵀ B, the input's push along the family
  double condition = 1.0;       // |w| |v| / |wᵀv|, the eigenvalue's condition number

  // r = Wt x (reduced coordinates of a state deviation).
  Eigen::VectorXd reduce(const Eigen::VectorXd& x) const;
  // K = Kr Wt, the full-state gain of a reduced gain Kr (m x (n−1)).
  Eigen::MatrixXd lift_gain(const Eigen::MatrixXd& Kr) const;
};

// Splits off the eigenvalue of A nearest to `near` (see FamilySplit). B is n x m.
// Throws std::invalid_argument on bad sizes or non-finite input; std::runtime_error if that
// eigenvalue is complex, not separated from the others (gap < 1e-8 max(1, |λ|)) or
// ill-conditioned (condition > 1e10).
FamilySplit split_family_mode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                              double near = 1.0);

}  // namespace gymsim
