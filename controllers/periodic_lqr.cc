#include "controllers/periodic_lqr.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace gymsim {
namespace {

void check(const std::vector<Eigen::MatrixXd>& A, const std::vector<Eigen::MatrixXd>& B,
           const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  if (A.empty() || A.size() != B.size())
    throw std::invalid_argument("periodic_lqr: A and B must be non-empty cycles of one length");
  const Eigen::Index n = A[0].rows(), m = B[0].cols();
  for (size_t i = 0; i < A.size(); ++i) {
    if (A[i].rows() != n || A[i].cols() != n || B[i].rows() != n || B[i].cols() != m)
      throw std::invalid_argument("periodic_lqr: A_" + std::to_string(i) + ", B_" +
                                  std::to_string(i) + " do not match A_0, B_0");
    if (!A[i].allFinite() || !B[i].allFinite())
      throw std::invalid_argument("periodic_lqr: A_" + std::to_string(i) + " or B_" +
                                  std::to_string(i) + " is not finite");
  }
  if (Q.rows() != n || Q.cols() != n || R.rows() != m || R.cols() != m || !Q.allFinite() ||
      !R.allFinite())
    throw std::invalid_argument("periodic_lqr: Q must be n x n and R m x m, finite");
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success)
    throw std::invalid_argument("periodic_lqr: R must be symmetric positive definite");
}

}  // namespace

PeriodicLqrResult periodic_lqr(const std::vector<Eigen::MatrixXd>& A,
                               const std::vector<Eigen::MatrixXd>& B, const Eigen::MatrixXd& Q,
                               const Eigen::MatrixXd& R, const std::function<void()>& after_sweep,
                               int max_sweeps, double tol) {
  check(A, B, Q, R);
  const size_t N = A.size();
  PeriodicLqrResult r;
  r.K.resize(N);
  r.P.resize(N);
  Eigen::MatrixXd next = Q;  // P_{i+1}; P_N = Q before the first sweep
  bool settled = false;
  for (r.sweeps = 1; r.sweeps <= max_sweeps && !settled; ++r.sweeps) {
    const Eigen::MatrixXd end = next;  // this sweep's P_N
    for (size_t k = N; k-- > 0;) {
      const Eigen::MatrixXd PB = next * B[k];
      const Eigen::MatrixXd S = R + B[k].transpose() * PB;
      r.K[k] = -S.llt().solve(PB.transpose() * A[k]);
      const Eigen::MatrixXd P = Q + A[k].transpose() * next * (A[k] + B[k] * r.K[k]);
      r.P[k] = 0.5 * (P + P.transpose());
      next = r.P[k];
    }
    // periodic once the sweep's P_0 is the P_N it started from
    settled = (next - end).norm() <= tol * (1 + next.norm());
    if (after_sweep) after_sweep();
  }
  --r.sweeps;
  if (!settled || !next.allFinite())
    throw std::runtime_error("periodic_lqr: the periodic Riccati iteration did not settle in " +
                             std::to_string(max_sweeps) + " sweeps");
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(A[0].rows(), A[0].rows());
  for (size_t k = 0; k < N; ++k) M = (A[k] + B[k] * r.K[k]) * M;
  r.spectral_radius =
      Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!(r.spectral_radius < 1))
    throw std::runtime_error(
        "periodic_lqr: the closed loop's monodromy is not Schur (spectral "
        "radius " +
        std::to_string(r.spectral_radius) + ")");
  return r;
}

}  // namespace gymsim
