// Discrete-time LQR: the gain K of u = K x minimising sum x'Qx + u'Ru for
// x(k+1) = A x(k) + B u(k), so that A + B K is Schur (the sign convention of
// paper 1, where poles are those of A + B K).
//
// The Riccati equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA is solved by the
// structure-preserving doubling algorithm (Chu, Fan, Lin 2005), which converges
// quadratically; the result is checked (residual and closed-loop spectrum).
#pragma once

#include <Eigen/Core>

namespace gymsim {

struct LqrResult {
  Eigen::MatrixXd K;           // m x n, u = K x
  Eigen::MatrixXd P;           // the stabilising solution of the DARE
  double residual = 0;         // |DARE residual| / |P|
  double spectral_radius = 0;  // of A + B K
  int iterations = 0;
};

// Throws std::invalid_argument on mismatched sizes, non-finite input, Q not
// symmetric positive semi-definite or R not symmetric positive definite, and
// std::runtime_error when no stabilising solution is found.
LqrResult discrete_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R);

}  // namespace gymsim
