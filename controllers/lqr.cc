#include "controllers/lqr.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <stdexcept>
#include <string>

namespace gymsim {

LqrResult discrete_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m) {
    throw std::invalid_argument("discrete_lqr: sizes of A, B, Q, R do not match");
  }
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw std::invalid_argument("discrete_lqr: non-finite input");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * (1 + Q.norm()) ||
      (R - R.transpose()).norm() > 1e-12 * (1 + R.norm())) {
    throw std::invalid_argument("discrete_lqr: Q and R must be symmetric");
  }
  Eigen::LLT<Eigen::MatrixXd> r_llt(R);
  if (r_llt.info() != Eigen::Success)
    throw std::invalid_argument("discrete_lqr: R must be positive definite");
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues().minCoeff() <
      -1e-12 * (1 + Q.norm())) {
    throw std::invalid_argument("discrete_lqr: Q must be positive semi-definite");
  }

  // doubling: A_k -> 0, H_k -> P
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A, Gk = B * r_llt.solve(B.transpose()), Hk = Q;
  LqrResult out;
  for (out.iterations = 1; out.iterations <= 100; ++out.iterations) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak);  // (I + G H)^-1 A
    const Eigen::MatrixXd WG = W.solve(Gk);  // (I + G H)^-1 G
    const Eigen::MatrixXd H_next = Hk + Ak.transpose() * Hk * WA;
    Gk = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (H_next - Hk).norm() / (1 + H_next.norm());
    Hk = 0.5 * (H_next + H_next.transpose());
    if (!Hk.allFinite()) break;
    if (change < 1e-15 || Ak.norm() < 1e-300) break;
  }
  out.P = Hk;
  const Eigen::MatrixXd S = R + B.transpose() * out.P * B;
  out.K = -S.ldlt().solve(B.transpose() * out.P * A);
  const Eigen::MatrixXd res =
      Q + A.transpose() * out.P * A - out.P + A.transpose() * out.P * B * out.K;
  out.residual = res.norm() / (1 + out.P.norm());
  out.spectral_radius =
      Eigen::EigenSolver<Eigen::MatrixXd>(A + B * out.K, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!out.P.allFinite() || !(out.spectral_radius < 1) || !(out.residual < 1e-8)) {
    throw std::runtime_error("discrete_lqr: no stabilising solution (spectral radius " +
                             std::to_string(out.spectral_radius) + ", residual " +
                             std::to_string(out.residual) + "); is (A, B) stabilisable?");
  }
  return out;
}

}  // namespace gymsim
