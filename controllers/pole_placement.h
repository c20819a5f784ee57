#pragma once

// Multi-input pole placement for discrete-time systems x(k+1) = A x(k) + B u(k), u = K x,
// through SLICOT SB01BD (Varga's Schur method). Eigen only; no MuJoCo here.

#include <vector>

#include <Eigen/Dense>

namespace gymsim {

// Options of place_poles().
struct PolePlacementOptions {
  // every achieved eigenvalue of A + BK must lie within
  // relative_tolerance * max(1, |requested|) of its (optimally matched) requested pole;
  // otherwise place_poles() throws std::runtime_error.
  double relative_tolerance = 1e-8;
  // if true, eigenvalues that SB01BD finds uncontrollable stay
  // where they are (listed in the report) instead of raising std::runtime_error; the requested
  // poles that could not be used are listed in the report too.
  bool allow_uncontrollable = false;
  // SB01BD's TOL, the absolute level below which entries of
  // (the Schur-transformed) B are taken as zero; <= 0 selects SB01BD's default
  // n * eps * max(|A|_1, |B|_1).
  double controllability_tolerance = 0.0;

  // Throws std::invalid_argument on a negative or non-finite tolerance.
  void validate() const;
};

// What place_poles() did.
struct PolePlacementReport {
  // The requested poles, reordered as passed to SB01BD (real ones, then conjugate pairs).
  Eigen::VectorXcd requested;
  // eig(A + B K), computed from the returned K.
  Eigen::VectorXcd achieved;
  // The requested poles SB01BD assigned (NAP of them).
  Eigen::VectorXcd assigned;
  // The requested poles left unused because modes were uncontrollable (n - NAP of them).
  Eigen::VectorXcd unassigned;
  // The open-loop eigenvalues SB01BD found uncontrollable (NUP of them); they are also
  // eigenvalues of A + B K.
  Eigen::VectorXcd uncontrollable;
  // max over matched pairs of |achieved - expected|, where expected = assigned ∪
  // uncontrollable and the matching minimises the largest distance (see match_spectra()).
  double max_distance = 0.0;
  // SB01BD's NAP (assigned), NUP (uncontrollable) and IWARN (number of steps that violated
  // the numerical-stability bound |F_i| <= 100 |A| / |B|).
  int num_assigned = 0;
  int num_uncontrollable = 0;
  int num_stability_warnings = 0;
};

// Returns K (m x n) such that eig(A + B K) = poles (the sign convention of paper 1, eq. 37:
// closed loop A + B K). A is n x n, B is n x m (m >= 1), poles has n entries; complex poles
// must come in conjugate pairs (any order). The result is checked: eig(A + B K) must match the
// request to options.relative_tolerance.
// Throws std::invalid_argument on bad sizes, non-finite entries or unpaired complex poles;
// std::runtime_error if modes are uncontrollable (unless options.allow_uncontrollable), if
// SB01BD fails, or if the accuracy check fails.
Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::VectorXcd& poles, const PolePlacementOptions& options,
                            PolePlacementReport* report = nullptr);

// place_poles() with default options.
Eigen::MatrixXd place_poles(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                            const Eigen::VectorXcd& poles, PolePlacementReport* report = nullptr);

// Optimal bottleneck matching of two multisets of complex numbers of equal size: returns
// perm with b[perm[i]] matched to a[i], minimising max_i |a[i] - b[perm[i]]|.
// Throws std::invalid_argument if the sizes differ.
std::vector<int> match_spectra(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

// max_i |a[i] - b[perm[i]]| for the matching of match_spectra() (0 for empty sets).
double spectrum_distance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b);

}  // namespace gymsim
