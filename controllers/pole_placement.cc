#include "controllers/pole_placement.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "controllers/slicot_lock.h"

// SLICOT SB01BD (Fortran 77): all arguments by reference, hidden CHARACTER lengths last.
extern "C" void sb01bd_(const char* dico, const int* n, const int* m, const int* np,
                        const double* alpha, double* a, const int* lda, double* b, const int* ldb,
                        double* wr, double* wi, int* nfp, int* nap, int* nup, double* f,
                        const int* ldf, double* z, const int* ldz, const double* tol, double* dwork,
                        const int* ldwork, int* iwarn, int* info, std::size_t dico_len);

namespace gymsim {
namespace {

std::string format_complex(const std::complex<double>& z) {
  std::ostringstream s;
  s.precision(10);
  s << z.real();
  if (z.imag() != 0.0) s << (z.imag() < 0 ? "-" : "+") << std::abs(z.imag()) << "i";
  return s.str();
}

std::string format_list(const Eigen::VectorXcd& v) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format_complex(v[i]);
  return out + ")";
}

// Orders poles as SB01BD wants them (conjugate pairs consecutive, positive imaginary part
// first) and snaps the pairs to exact conjugates. Throws on unpaired complex poles.
Eigen::VectorXcd pair_conjugates(const Eigen::VectorXcd& poles) {
  const Eigen::Index n = poles.size();
  // A pole is real if |Im| <= 1e-12 max(1, |z|); pairs match to the same relative level.
  constexpr double kPairTolerance = 1e-12;
  std::vector<bool> used(static_cast<std::size_t>(n), false);
  std::vector<std::complex<double>> reals, pairs;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (used[i]) continue;
    const std::complex<double> z = poles[i];
    const double scale = kPairTolerance * std::max(1.0, std::abs(z));
    used[i] = true;
    if (std::abs(z.imag()) <= scale) {
      reals.emplace_back(z.real(), 0.0);
      continue;
    }
    Eigen::Index partner = -1;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < n; ++j) {
      if (used[j]) continue;
      const double d = std::abs(poles[j] - std::conj(z));
      if (d <= scale && d < best) best = d, partner = j;
    }
    if (partner < 0)
      throw std::invalid_argument("place_poles: complex pole " + format_complex(z) +
                                  " has no conjugate partner in the request");
    used[partner] = true;
    const std::complex<double> mean = 0.5 * (z + std::conj(poles[partner]));
    pairs.emplace_back(mean.real(), std::abs(mean.imag()));
    pairs.emplace_back(mean.real(), -std::abs(mean.imag()));
  }
  Eigen::VectorXcd out(n);
  Eigen::Index k = 0;
  for (const auto& z : reals) out[k++] = z;
  for (const auto& z : pairs) out[k++] = z;
  return out;
}

// Kuhn's augmenting path for a bipartite matching restricted to edges with d <= limit.
bool augment(int i, double limit, const Eigen::MatrixXd& d, std::vector<int>& match_b,
             std::vector<bool>& seen) {
  for (int j = 0; j < static_cast<int>(d.cols()); ++j) {
    if (seen[j] || d(i, j) > limit) continue;
    seen[j] = true;
    if (match_b[j] < 0 || augment(match_b[j], limit, d, match_b, seen)) {
      match_b[j] = i;
      return true;
    }
  }
  return false;
}

bool perfect_matching(double limit, const Eigen::MatrixXd& d, std::vector<int>& match_b) {
  const int n = static_cast<int>(d.rows());
  match_b.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    std::vector<bool> seen(static_cast<std::size_t>(n), false);
    if (!augment(i, limit, d, match_b, seen)) return false;
  }
  return true;
}

// Eigenvalues of a block of a real (quasi-triangular) matrix.
Eigen::VectorXcd block_eigenvalues(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return Eigen::VectorXcd(0);
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues();
}

}  // namespace

void PolePlacementOptions::validate() const {
  if (!(std::isfinite(relative_tolerance) && relative_tolerance > 0.0))
    throw std::invalid_argument("PolePlacementOptions: relative_tolerance must be finite and > 0");
  if (!std::isfinite(controllability_tolerance))
    throw std::invalid_argument("PolePlacementOptions: controllability_tolerance must be finite");
}

std::vector<int> match_spectra(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("match_spectra: sizes differ (" + std::to_string(a.size()) +
                                " vs " + std::to_string(b.size()) + ")");
  const Eigen::Index n = a.size();
  if (n == 0) return {};
  Eigen::MatrixXd d(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) d(i, j) = std::abs(a[i] - b[j]);
  // Bottleneck assignment: the smallest threshold that admits a perfect matching.
  std::vector<double> levels(d.data(), d.data() + d.size());
  std::sort(levels.begin(), levels.end());
  std::size_t lo = 0, hi = levels.size() - 1;
  std::vector<int> match_b;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (perfect_matching(levels[mid], d, match_b))
      hi = mid;
    else
      lo = mid + 1;
  }
  perfect_matching(levels[lo], d, match_b);
  std::vector<int> perm(static_cast<std::size_t>(n), -1);
  for (int j = 0; j < static_cast<int>(n); ++j) perm[static_cast<std::size_t>(match_b[j])] = j;
  return perm;
}

double spectrum_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  const std::vector<int> perm = match_spectra(a, b);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(a[i] - b[perm[static_cast<std::size_t>(i)]]));
  return worst;
}

Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::VectorXcd& poles, PolePlacementReport* report) {
  return place_poles(A, B, poles, PolePlacementOptions{}, report);
}

namespace {

void check_system(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                  const Eigen::VectorXcd& poles) {
  const Eigen::Index n = A.rows();
  if (n < 1 || A.cols() != n)
    throw std::invalid_argument("place_poles: A must be square and non-empty, got " +
                                std::to_string(A.rows()) + "x" + std::to_string(A.cols()));
  if (B.rows() != n || B.cols() < 1)
    throw std::invalid_argument("place_poles: B must be " + std::to_string(n) +
                                " x m with m >= 1, got " + std::to_string(B.rows()) + "x" +
                                std::to_string(B.cols()));
  if (poles.size() != n)
    throw std::invalid_argument("place_poles: need " + std::to_string(n) + " poles, got " +
                                std::to_string(poles.size()));
  if (!A.allFinite() || !B.allFinite() || !poles.allFinite())
    throw std::invalid_argument("place_poles: A, B and poles must be finite");
  if (n > std::numeric_limits<int>::max() / 8 || B.cols() > std::numeric_limits<int>::max() / 8)
    throw std::invalid_argument("place_poles: system too large for SB01BD's integers");
}

// What SB01BD returns: Z'(A + BF)Z in a, the gain f, the poles in wr, wi (the NAP assigned
// first), and its counts.
struct Sb01bdResult {
  Eigen::MatrixXd a, f;
  Eigen::VectorXd wr, wi;
  int nfp = 0, nap = 0, nup = 0, iwarn = 0, info = 0;
};

Sb01bdResult call_sb01bd(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                         const Eigen::VectorXcd& requested, double tol) {
  // DICO = 'D'; ALPHA = 0 fixes the eigenvalues with modulus < 0, i.e. none, so every
  // eigenvalue of A is considered for assignment (a large ALPHA would freeze them all).
  const char dico = 'D';
  const int ni = static_cast<int>(A.rows()), mi = static_cast<int>(B.cols()), np = ni;
  const double alpha = 0.0;
  Sb01bdResult r;
  r.a = A;
  Eigen::MatrixXd b = B, z(ni, ni);
  r.f = Eigen::MatrixXd::Zero(mi, ni);
  r.wr = requested.real();
  r.wi = requested.imag();
  // Minimum max(1, 5m, 5n, 2n + 4m); more lets DGEES block.
  const int ldwork = std::max({1, 5 * mi, 5 * ni, 2 * ni + 4 * mi}) + 64 * ni;
  Eigen::VectorXd dwork(ldwork);
  // SLICOT makes no reentrancy promise: one call at a time (controllers/slicot_lock.h).
  const std::lock_guard<std::mutex> lock(slicot_mutex());
  sb01bd_(&dico, &ni, &mi, &np, &alpha, r.a.data(), &ni, b.data(), &ni, r.wr.data(), r.wi.data(),
          &r.nfp, &r.nap, &r.nup, r.f.data(), &mi, z.data(), &ni, &tol, dwork.data(), &ldwork,
          &r.iwarn, &r.info, 1);
  return r;
}

PolePlacementReport make_report(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                const Eigen::VectorXcd& requested, const Sb01bdResult& s) {
  const int np = static_cast<int>(requested.size());
  PolePlacementReport r;
  r.requested = requested;
  r.num_assigned = s.nap;
  r.num_uncontrollable = s.nup;
  r.num_stability_warnings = s.iwarn;
  // On exit the leading NAP entries of WR, WI are the assigned poles, the rest unassigned.
  r.assigned.resize(s.nap);
  r.unassigned.resize(np - s.nap);
  for (int i = 0; i < np; ++i) {
    const std::complex<double> p(s.wr[i], s.wi[i]);
    if (i < s.nap)
      r.assigned[i] = p;
    else
      r.unassigned[i - s.nap] = p;
  }
  // The trailing NUP x NUP block of Z'(A + BF)Z holds the uncontrollable eigenvalues.
  r.uncontrollable = block_eigenvalues(s.a.bottomRightCorner(s.nup, s.nup));
  r.achieved = block_eigenvalues(A + B * s.f);
  return r;
}

// SB01BD's own failures, before its output is read
void check_call(const Sb01bdResult& s) {
  if (s.info < 0)  // Cannot happen after check_system; kept as a guard.
    throw std::runtime_error("place_poles: SB01BD rejected argument " + std::to_string(-s.info));
  if (s.info == 1 || s.info == 2)
    throw std::runtime_error("place_poles: SB01BD failed (INFO = " + std::to_string(s.info) +
                             ": real Schur form of A could not be computed or reordered)");
  if (s.nfp != 0)  // ALPHA = 0 fixes nothing.
    throw std::runtime_error("place_poles: SB01BD unexpectedly kept " + std::to_string(s.nfp) +
                             " eigenvalues fixed");
}

// every mode either assigned or, when allowed, left uncontrollable
void check_counts(const Sb01bdResult& s, const PolePlacementReport& r, int n,
                  const PolePlacementOptions& options) {
  if (s.nap < n && !options.allow_uncontrollable) {
    std::ostringstream m;
    m << "place_poles: " << s.nup << " of " << n << " modes are uncontrollable and cannot be moved"
      << " (eigenvalues " << format_list(r.uncontrollable) << "); " << n - s.nap
      << " requested poles were not placed " << format_list(r.unassigned);
    if (s.info == 4) m << " (SB01BD INFO = 4: a complex pair cannot go on a real eigenvalue)";
    throw std::runtime_error(m.str());
  }
  if (s.nap + s.nup != n)
    throw std::runtime_error("place_poles: SB01BD assigned " + std::to_string(s.nap) +
                             " poles and found " + std::to_string(s.nup) +
                             " uncontrollable of n = " + std::to_string(n) +
                             " (INFO = " + std::to_string(s.info) + ")");
}

// achieved against expected (assigned ∪ uncontrollable), matched optimally: the largest
// distance into r.max_distance; the largest relative one returned
double accuracy(PolePlacementReport& r) {
  const Eigen::Index n = r.achieved.size();
  Eigen::VectorXcd expected(n);
  expected << r.assigned, r.uncontrollable;
  const std::vector<int> perm = match_spectra(expected, r.achieved);
  double worst_relative = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double d = std::abs(expected[i] - r.achieved[perm[static_cast<std::size_t>(i)]]);
    r.max_distance = std::max(r.max_distance, d);
    worst_relative = std::max(worst_relative, d / std::max(1.0, std::abs(expected[i])));
  }
  return worst_relative;
}

}  // namespace

Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::VectorXcd& poles, const PolePlacementOptions& options,
                            PolePlacementReport* report) {
  options.validate();
  check_system(A, B, poles);
  const Eigen::VectorXcd requested = pair_conjugates(poles);
  const Sb01bdResult s = call_sb01bd(A, B, requested, options.controllability_tolerance);
  check_call(s);
  PolePlacementReport r = make_report(A, B, requested, s);
  if (report) *report = r;
  check_counts(s, r, static_cast<int>(A.rows()), options);
  const double worst_relative = accuracy(r);
  if (report) *report = r;
  if (worst_relative > options.relative_tolerance) {
    Eigen::VectorXcd expected(r.achieved.size());
    expected << r.assigned, r.uncontrollable;
    std::ostringstream m;
    m << "place_poles: eig(A + BK) = " << format_list(r.achieved) << " misses the request "
      << format_list(expected) << " by " << worst_relative << " (relative) > "
      << options.relative_tolerance << "; |K| = " << s.f.norm() << ", " << s.iwarn
      << " SB01BD stability warnings";
    throw std::runtime_error(m.str());
  }
  return s.f;
}

}  // namespace gymsim
