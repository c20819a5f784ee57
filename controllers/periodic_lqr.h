// Discrete periodic LQR: the gains K_i of u_i = K_i x_i minimising sum_i x_i'Q x_i + u_i'R u_i
// for x_{i+1} = A_i x_i + B_i u_i, with A_i, B_i periodic in i (period N = A.size()), so that
// the closed loop's monodromy (A_{N-1} + B_{N-1} K_{N-1}) ... (A_0 + B_0 K_0) is Schur. The sign
// convention is lqr.h's (poles those of A + B K).
//
// The periodic Riccati difference equation
//   P_i = Q + A_i' P_{i+1} A_i - A_i' P_{i+1} B_i (R + B_i' P_{i+1} B_i)^-1 B_i' P_{i+1} A_i
// is iterated backwards around the cycle, P_N = P_0, from P_N = Q until P_0 changes by less
// than `tol` (relative) over one sweep: for a stabilisable and detectable periodic pair the
// iteration converges to the stabilising periodic solution (Bittanti, Colaneri, De Nicolao,
// "The periodic Riccati equation", 1991), geometrically at about the square of the closed
// loop's spectral radius per sweep.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

namespace gymsim {

struct PeriodicLqrResult {
  std::vector<Eigen::MatrixXd> K;  // m x n each, u_i = K_i x_i
  std::vector<Eigen::MatrixXd> P;  // the periodic solution, P_i
  int sweeps = 0;                  // sweeps of the cycle until P_0 settled
  double spectral_radius = 0;      // of the closed loop's monodromy
};

// Throws std::invalid_argument for an empty cycle, sizes that do not match, non-finite entries
// or R not symmetric positive definite; std::runtime_error when P_0 has not settled after
// max_sweeps sweeps or the closed loop is not Schur. `after_sweep` (may be empty) is called after
// each sweep: a caller's interrupt, which stops the iteration by throwing.
PeriodicLqrResult periodic_lqr(const std::vector<Eigen::MatrixXd>& A,
                               const std::vector<Eigen::MatrixXd>& B, const Eigen::MatrixXd& Q,
                               const Eigen::MatrixXd& R,
                               const std::function<void()>& after_sweep = {}, int max_sweeps = 1000,
                               double tol = 1e-10);

}  // namespace gymsim
