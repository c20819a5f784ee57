// The structure-preserving doubling algorithm (Chu, Fan, Lin 2005) for the discrete Riccati
// equation P = Q + A'PA - A'PB (R + B'PB)^-1 B'PA: the solver discrete_lqr() used before it
// called SLICOT SB02OD, kept here as an independent cross-check of SB02OD's solution.
#pragma once

#include <Eigen/Dense>

namespace gymsim::testing {

struct DoublingResult {
  Eigen::MatrixXd P, K;  // K = -(R + B'PB)^-1 B'PA, u = K x
  int iterations = 0;
  bool finite = true;
};

// A_k -> 0 and H_k -> P quadratically when (A, B) is stabilisable and the symplectic pencil has
// no eigenvalue on the unit circle; stops when H_k changes by less than 1e-15 relatively.
inline DoublingResult riccati_doubling(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                       const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A, Gk = B * R.llt().solve(B.transpose()), Hk = Q;
  DoublingResult out;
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
  out.finite = Hk.allFinite();
  const Eigen::MatrixXd S = R + B.transpose() * out.P * B;
  out.K = -S.ldlt().solve(B.transpose() * out.P * A);
  return out;
}

}  // namespace gymsim::testing
