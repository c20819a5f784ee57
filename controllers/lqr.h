// Discrete-time LQR: the gain K of u = K x minimising sum x'Qx + u'Ru for
// x(k+1) = A x(k) + B u(k), so that A + B K is Schur (the sign convention of
// paper 1, where poles are those of A + B K).
//
// The Riccati equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA is solved by SLICOT SB02OD
// (Van Dooren's method of deflating subspaces: the extended (2n + m) symplectic pencil is
// compressed to order 2n, reduced by QZ to ordered generalised Schur form with the n stable
// eigenvalues first, and P = U21 U11^-1 from the stable deflating subspace), called with B and
// R as given and no cross term. K = -(R + B'PB)^-1 B'PA is then formed here, and the result is
// checked independently of SB02OD: the DARE residual must be below 1e-8 (relative to 1 + |P|)
// and the spectral radius of A + B K below 1, otherwise no stabilising solution was found.
#pragma once

#include <Eigen/Core>

namespace gymsim {

struct LqrResult {
  Eigen::MatrixXd K;           // m x n, u = K x
  Eigen::MatrixXd P;           // the stabilising solution of the DARE
  double residual = 0;         // |DARE residual|_F / (1 + |P|_F)
  double spectral_radius = 0;  // of A + B K
  // SB02OD's estimate of the reciprocal 1-norm condition number of U11, the matrix P is
  // solved from: small values (near machine epsilon) mean P is inaccurate.
  double rcond = 0;
  // The Schur method is direct: always 0 (kept for callers of the former iterative solver).
  int iterations = 0;
};

// Throws std::invalid_argument on mismatched sizes or an empty A or B, non-finite input, Q not
// symmetric positive semi-definite or R not symmetric positive definite, and
// std::runtime_error when no stabilising solution is found (SB02OD's failures included, each
// with its INFO code and what it means).
LqrResult discrete_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R);

}  // namespace gymsim
