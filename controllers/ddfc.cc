#include "controllers/ddfc.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "controllers/pole_placement.h"

namespace gymsim {
namespace {

// I − cA is treated as singular when LU's reciprocal condition estimate is below this
// (the inverse would carry no correct digits beyond ~4).
constexpr double kMinRcond = 1e-12;

std::string dims(const Eigen::MatrixXd& M) {
  return std::to_string(M.rows()) + "x" + std::to_string(M.cols());
}

void check_plant(const char* who, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  if (A.rows() < 1 || A.cols() != A.rows())
    throw std::invalid_argument(std::string(who) + ": A must be square and non-empty, got " +
                                dims(A));
  if (B.rows() != A.rows())
    throw std::invalid_argument(std::string(who) + ": B must have " + std::to_string(A.rows()) +
                                " rows, got " + dims(B));
  if (!A.allFinite() || !B.allFinite())
    throw std::invalid_argument(std::string(who) + ": A and B must be finite");
}

void check_gain(const char* who, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                const Eigen::MatrixXd& K) {
  check_plant(who, A, B);
  if (K.rows() != B.cols() || K.cols() != A.rows())
    throw std::invalid_argument(std::string(who) + ": K must be " + std::to_string(B.cols()) + "x" +
                                std::to_string(A.rows()) + ", got " + dims(K));
  if (!K.allFinite()) throw std::invalid_argument(std::string(who) + ": K must be finite");
}

void check_mu(const char* who, double mu) {
  if (!std::isfinite(mu) || mu == 0.0)
    throw std::invalid_argument(std::string(who) + ": mu must be finite and nonzero, got " +
                                std::to_string(mu));
}

// (I − cA)⁻¹, throwing if it is numerically singular.
Eigen::MatrixXd inverse_of_identity_minus(const char* who, double c, const Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - c * A;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(M);
  const double rcond = lu.rcond();
  if (!(rcond >= kMinRcond))
    throw std::invalid_argument(std::string(who) + ": I - " + (c == 1.0 ? "" : "mu ") +
                                "A is singular (rcond " + std::to_string(rcond) +
                                "); an eigenvalue of " + (c == 1.0 ? "A" : "mu A") +
                                " is 1 (e.g. the family mode: use split_family_mode first)");
  return lu.inverse();
}

}  // namespace

void DdfcCompensator::validate(Eigen::Index n, Eigen::Index m) const {
  const Eigen::Index nh = Ahat.rows();
  if (Ahat.cols() != nh || Bhat.rows() != nh || Bhat.cols() != n || Chat.rows() != m ||
      Chat.cols() != nh || Dhat.rows() != m || Dhat.cols() != n)
    throw std::invalid_argument("DdfcCompensator: sizes Ahat " + dims(Ahat) + ", Bhat " +
                                dims(Bhat) + ", Chat " + dims(Chat) + ", Dhat " + dims(Dhat) +
                                " do not fit n = " + std::to_string(n) +
                                ", m = " + std::to_string(m));
  if (!Ahat.allFinite() || !Bhat.allFinite() || !Chat.allFinite() || !Dhat.allFinite())
    throw std::invalid_argument("DdfcCompensator: matrices must be finite");
  check_mu("DdfcCompensator", mu);
}

Eigen::MatrixXd ddfc_closed_loop(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                 const DdfcCompensator& c) {
  check_plant("ddfc_closed_loop", A, B);
  const Eigen::Index n = A.rows(), nh = c.Ahat.rows();
  c.validate(n, B.cols());
  // Eq. (26).
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(2 * n + nh, 2 * n + nh);
  const Eigen::MatrixXd BD = c.mu * B * c.Dhat;
  Ac.block(0, 0, n, n) = A + BD;
  Ac.block(0, n, n, n) = -BD;
  Ac.block(0, 2 * n, n, nh) = B * c.Chat;
  Ac.block(n, 0, n, n).setIdentity();
  Ac.block(2 * n, 0, nh, n) = c.mu * c.Bhat;
  Ac.block(2 * n, n, nh, n) = -c.mu * c.Bhat;
  Ac.block(2 * n, 2 * n, nh, nh) = c.Ahat;
  return Ac;
}

Eigen::VectorXcd ddfc_spectrum(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const DdfcCompensator& controller) {
  const Eigen::MatrixXd Ac = ddfc_closed_loop(A, B, controller);
  return Eigen::EigenSolver<Eigen::MatrixXd>(Ac, false).eigenvalues();
}

double spectral_radius(const Eigen::MatrixXd& M) {
  if (M.rows() != M.cols())
    throw std::invalid_argument("spectral_radius: matrix must be square, got " + dims(M));
  if (M.size() == 0) return 0.0;
  if (!M.allFinite()) throw std::invalid_argument("spectral_radius: matrix must be finite");
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

bool is_schur(const Eigen::MatrixXd& M, double margin) {
  if (!std::isfinite(margin)) throw std::invalid_argument("is_schur: margin must be finite");
  return spectral_radius(M) < 1.0 - margin;
}

DdfcCompensator ddfc_paper(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           const Eigen::MatrixXd& K, double mu) {
  check_gain("ddfc_paper", A, B, K);
  check_mu("ddfc_paper", mu);
  const Eigen::MatrixXd S = inverse_of_identity_minus("ddfc_paper", 1.0, A);
  // Eq. (27).
  DdfcCompensator c;
  c.Ahat = S * B * K;
  c.Bhat = -S * B * K * A * S;
  c.Chat = K;
  c.Dhat = -K * A * S;
  c.mu = mu;
  return c;
}

Eigen::MatrixXd ddfc_paper_gain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::VectorXcd& poles, double mu) {
  check_plant("ddfc_paper_gain", A, B);
  check_mu("ddfc_paper_gain", mu);
  const Eigen::Index n = A.rows();
  inverse_of_identity_minus("ddfc_paper_gain", 1.0, A);  // det(I − A) ≠ 0 (37)
  const Eigen::MatrixXd T = inverse_of_identity_minus("ddfc_paper_gain", mu, A);
  const Eigen::MatrixXd Khat = place_poles(A, B, poles);
  // Eq. (37): K = K̂ (I − A)(I − μA)⁻¹.
  return Khat * (Eigen::MatrixXd::Identity(n, n) - A) * T;
}

Eigen::MatrixXd theorem1_matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::MatrixXd& K, double mu) {
  check_gain("theorem1_matrix", A, B, K);
  check_mu("theorem1_matrix", mu);
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd S = inverse_of_identity_minus("theorem1_matrix", 1.0, A);
  return A + B * K * (Eigen::MatrixXd::Identity(n, n) - mu * A) * S;
}

DdfcCompensator ddfc_general(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& K, double mu) {
  check_gain("ddfc_general", A, B, K);
  check_mu("ddfc_general", mu);
  const Eigen::MatrixXd S = inverse_of_identity_minus("ddfc_general", 1.0, A);
  // Third row of Q A_c Q zero: Â = SBĈ (32), B̂ = SBD̂ (34); (1,2) block zero: μD̂ = −KAS.
  DdfcCompensator c;
  c.Chat = K;
  c.Dhat = -(1.0 / mu) * K * A * S;
  c.Bhat = S * B * c.Dhat;
  c.Ahat = S * B * K;
  c.mu = mu;
  return c;
}

Eigen::VectorXd FamilySplit::reduce(const Eigen::VectorXd& x) const {
  if (x.size() != Wt.cols())
    throw std::invalid_argument("FamilySplit::reduce: x must have " + std::to_string(Wt.cols()) +
                                " entries, got " + std::to_string(x.size()));
  return Wt * x;
}

Eigen::MatrixXd FamilySplit::lift_gain(const Eigen::MatrixXd& Kr) const {
  if (Kr.cols() != Wt.rows() || Kr.rows() != Br.cols())
    throw std::invalid_argument("FamilySplit::lift_gain: Kr must be " + std::to_string(Br.cols()) +
                                "x" + std::to_string(Wt.rows()) + ", got " + dims(Kr));
  return Kr * Wt;
}

FamilySplit split_family_mode(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double near) {
  check_plant("split_family_mode", A, B);
  if (!std::isfinite(near)) throw std::invalid_argument("split_family_mode: near must be finite");
  const Eigen::Index n = A.rows();
  const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  Eigen::Index i0 = 0;
  (eig.array() - near).abs().minCoeff(&i0);
  const std::complex<double> lambda_c = eig[i0];
  // A real Schur 1x1 block gives an exactly real eigenvalue; a 2x2 block a complex pair.
  if (lambda_c.imag() != 0.0)
    throw std::runtime_error("split_family_mode: the eigenvalue nearest to " +
                             std::to_string(near) + " is complex (" +
                             std::to_string(lambda_c.real()) + (lambda_c.imag() < 0 ? "" : "+") +
                             std::to_string(lambda_c.imag()) + "i)");
  const double lambda = lambda_c.real();
  double gap = std::numeric_limits<double>::infinity();
  for (Eigen::Index j = 0; j < n; ++j)
    if (j != i0) gap = std::min(gap, std::abs(eig[j] - lambda_c));
  if (gap < 1e-8 * std::max(1.0, std::abs(lambda)))
    throw std::runtime_error("split_family_mode: eigenvalue " + std::to_string(lambda) +
                             " is not simple (nearest other eigenvalue at distance " +
                             std::to_string(gap) + ")");

  // Right and left null vectors of A − λI (smallest singular vectors).
  const Eigen::MatrixXd M = A - lambda * Eigen::MatrixXd::Identity(n, n);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  FamilySplit s;
  s.eigenvalue = lambda;
  s.right = svd.matrixV().col(n - 1);
  Eigen::VectorXd w = svd.matrixU().col(n - 1);
  const double wv = w.dot(s.right);
  s.condition = 1.0 / std::abs(wv);  // |w| = |v| = 1 here
  if (!(s.condition <= 1e10))
    throw std::runtime_error("split_family_mode: eigenvalue " + std::to_string(lambda) +
                             " is ill-conditioned (condition " + std::to_string(s.condition) + ")");
  s.left = w / wv;  // wᵀv = 1

  // V: the last n−1 Householder columns of w are an orthonormal basis of ker wᵀ.
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(s.left).householderQ();
  s.V = Q.rightCols(n - 1);
  s.Wt = s.V.transpose() * (Eigen::MatrixXd::Identity(n, n) - s.right * s.left.transpose());
  s.Ar = s.Wt * A * s.V;
  s.Br = s.Wt * B;
  s.b_family = s.left.transpose() * B;
  return s;
}

}  // namespace gymsim
