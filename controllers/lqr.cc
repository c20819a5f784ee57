#include "controllers/lqr.h"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "controllers/slicot_lock.h"

// SLICOT SB02OD (Fortran 77): all arguments by reference, the six hidden CHARACTER lengths
// last; BWORK is a LOGICAL (default kind, 4 bytes) array.
extern "C" void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
                        const char* jobl, const char* sort, const int* n, const int* m,
                        const int* p, double* a, const int* lda, double* b, const int* ldb,
                        double* q, const int* ldq, double* r, const int* ldr, double* l,
                        const int* ldl, double* rcond, double* x, const int* ldx, double* alfar,
                        double* alfai, double* beta, double* s, const int* lds, double* t,
                        const int* ldt, double* u, const int* ldu, const double* tol, int* iwork,
                        double* dwork, const int* ldwork, int* bwork, int* info,
                        std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len,
                        std::size_t uplo_len, std::size_t jobl_len, std::size_t sort_len);

namespace gymsim {
namespace {

void check_input(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                 const Eigen::MatrixXd& R) {
  const Eigen::Index n = A.rows(), m = B.cols();
  if (A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m) {
    throw std::invalid_argument("discrete_lqr: sizes of A, B, Q, R do not match");
  }
  if (n < 1 || m < 1) throw std::invalid_argument("discrete_lqr: A and B must be non-empty");
  if (n > std::numeric_limits<int>::max() / 32 || m > std::numeric_limits<int>::max() / 32)
    throw std::invalid_argument("discrete_lqr: system too large for SB02OD's integers");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite()) {
    throw std::invalid_argument("discrete_lqr: non-finite input");
  }
  if ((Q - Q.transpose()).norm() > 1e-12 * (1 + Q.norm()) ||
      (R - R.transpose()).norm() > 1e-12 * (1 + R.norm())) {
    throw std::invalid_argument("discrete_lqr: Q and R must be symmetric");
  }
  if (Eigen::LLT<Eigen::MatrixXd>(R).info() != Eigen::Success)
    throw std::invalid_argument("discrete_lqr: R must be positive definite");
  if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues().minCoeff() <
      -1e-12 * (1 + Q.norm())) {
    throw std::invalid_argument("discrete_lqr: Q must be positive semi-definite");
  }
}

// What SB02OD returns: the solution X, RCOND, the 2n generalised eigenvalues
// (alfar + i alfai) / beta of the symplectic pencil (the stable ones first) and INFO.
struct Sb02odResult {
  Eigen::MatrixXd X;
  Eigen::VectorXd alfar, alfai, beta;
  double rcond = 0;
  int info = 0;
};

// X = A'XA - A'XB (R + B'XB)^-1 B'XA + Q: discrete time, B and R given, Q and R not factored
// (upper triangles read), L = 0, stable eigenvalues first; TOL = 0 selects SB02OD's default
// (machine epsilon) for the singularity test of the compressed pencil.
Sb02odResult call_sb02od(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  const char dico = 'D', jobb = 'B', fact = 'N', uplo = 'U', jobl = 'Z', sort = 'S';
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols()), p = 0;
  const int nn = 2 * n, nnm = 2 * n + m, ldl = 1;
  const double tol = 0.0;
  Eigen::MatrixXd a = A, b = B, q = Q, r = R;  // SB02OD scales Q and R in place and restores them
  double l = 0.0;                              // not referenced with JOBL = 'Z'
  Sb02odResult out;
  out.X = Eigen::MatrixXd::Zero(n, n);
  out.alfar = out.alfai = out.beta = Eigen::VectorXd::Zero(nn);
  Eigen::MatrixXd s(nnm, nnm), t(nnm, nn), u(nn, nn);
  std::vector<int> iwork(static_cast<std::size_t>(std::max({1, m, nn})));
  std::vector<int> bwork(static_cast<std::size_t>(nn));
  // Minimum max(14n + 23, 16n, 2n + m, 3m); more lets DGGES block.
  const int ldwork = std::max({14 * n + 23, 16 * n, nnm, 3 * m}) + 64 * nnm;
  Eigen::VectorXd dwork(ldwork);
  const std::lock_guard<std::mutex> lock(slicot_mutex());  // see controllers/slicot_lock.h
  sb02od_(&dico, &jobb, &fact, &uplo, &jobl, &sort, &n, &m, &p, a.data(), &n, b.data(), &n,
          q.data(), &n, r.data(), &m, &l, &ldl, &out.rcond, out.X.data(), &n, out.alfar.data(),
          out.alfai.data(), out.beta.data(), s.data(), &nnm, t.data(), &nnm, u.data(), &nn, &tol,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &out.info, 1, 1, 1, 1, 1, 1);
  return out;
}

// how many of the pencil's 2n eigenvalues lie strictly inside the unit circle
int stable_count(const Sb02odResult& s) {
  int k = 0;
  for (Eigen::Index i = 0; i < s.beta.size(); ++i)
    k += std::hypot(s.alfar[i], s.alfai[i]) < std::abs(s.beta[i]);
  return k;
}

// SB02OD's own failures, before X is read
void check_call(const Sb02odResult& s, Eigen::Index n) {
  const std::string info = "SB02OD INFO = " + std::to_string(s.info);
  switch (s.info) {
    case 0:
      return;
    case 1:
      throw std::runtime_error("discrete_lqr: the extended matrix pencil is singular (" + info +
                               "); is R too small for B?");
    case 2:
      throw std::runtime_error("discrete_lqr: the QZ algorithm failed (" + info + ")");
    case 3:
      throw std::runtime_error("discrete_lqr: reordering the generalised eigenvalues failed (" +
                               info + ")");
    case 4:
      throw std::runtime_error(
          "discrete_lqr: rounding moved eigenvalues of the symplectic "
          "pencil across the unit circle (" +
          info + "); is an eigenvalue on or near it?");
    case 5:
      throw std::runtime_error(
          "discrete_lqr: no stabilising solution: the symplectic pencil has " +
          std::to_string(stable_count(s)) + " stable eigenvalues, not n = " + std::to_string(n) +
          " (" + info + "); is (A, B) stabilisable and no mode on the unit circle unseen by Q?");
    case 6:
      throw std::runtime_error(
          "discrete_lqr: no stabilising solution: the stable deflating "
          "subspace does not give X (" +
          info + ", singular U11); is (A, B) stabilisable?");
    default:  // INFO < 0 cannot happen after check_input; kept as a guard.
      throw std::runtime_error("discrete_lqr: SB02OD failed (" + info + ")");
  }
}

}  // namespace

LqrResult discrete_lqr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R) {
  check_input(A, B, Q, R);
  const Sb02odResult s = call_sb02od(A, B, Q, R);
  check_call(s, A.rows());
  LqrResult out;
  out.P = 0.5 * (s.X + s.X.transpose());
  out.rcond = s.rcond;
  const Eigen::MatrixXd S = R + B.transpose() * out.P * B;
  out.K = -S.ldlt().solve(B.transpose() * out.P * A);
  const Eigen::MatrixXd res =
      Q + A.transpose() * out.P * A - out.P + A.transpose() * out.P * B * out.K;
  out.residual = res.norm() / (1 + out.P.norm());
  out.spectral_radius =
      Eigen::EigenSolver<Eigen::MatrixXd>(A + B * out.K, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!out.P.allFinite() || !out.K.allFinite() || !(out.spectral_radius < 1) ||
      !(out.residual < 1e-8)) {
    throw std::runtime_error("discrete_lqr: no stabilising solution (spectral radius " +
                             std::to_string(out.spectral_radius) + ", residual " +
                             std::to_string(out.residual) + "); is (A, B) stabilisable?");
  }
  return out;
}

}  // namespace gymsim
