#include "controllers/composite_law.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "controllers/field_error.h"

namespace gymsim {
namespace {

[[noreturn]] void reject(const std::string& why) {
  throw std::invalid_argument("composite: " + why);
}

bool finite_positive(double x) { return std::isfinite(x) && x > 0; }

}  // namespace

const char* to_string(CompositeParams::OnSingular on_singular) {
  return on_singular == CompositeParams::OnSingular::stop ? "stop" : "saturate";
}

bool composite_hurwitz(double K2, double K3, double K4) {
  // Routh array of s^3 + K4 s^2 + K3 s + K2: first column 1, K4, (K4 K3 - K2)/K4, K2
  return K4 > 0 && K2 > 0 && K4 * K3 > K2;
}

void CompositeParams::validate(int n) const {
  if (n < 2) reject("a chain needs at least 2 links");
  if (!finite_positive(theta)) throw FieldError("theta", "must be > 0");
  if (!k.allFinite()) throw FieldError("k", "must be finite");
  if (!(k[0] > 0)) throw FieldError("k", "needs K1 > 0 (Theorem 1)");
  if (!composite_hurwitz(k[1], k[2], k[3])) {
    throw FieldError("k",
                     "gives s^3 + K4 s^2 + K3 s + K2 that is not Hurwitz (needs K4 > 0, K2 > 0, "
                     "K4 K3 > K2; Theorem 1)");
  }
  if (center < 1 || center > n - 1) {
    throw FieldError("center", "must be in [1, " + std::to_string(n - 1) +
                                   "] (the index of an actuated joint; 1 is q2)");
  }
  const Eigen::Index pairs = k_slow.size() / 2;
  if (k_slow.size() % 2 != 0 || (pairs != 1 && pairs != n - 2)) {
    throw FieldError("k_slow", "needs 2 values (K_i1, K_i2 for every other joint) or " +
                                   std::to_string(2 * (n - 2)) + " (one pair per joint)");
  }
  for (Eigen::Index i = 0; i < k_slow.size(); ++i) {
    if (!finite_positive(k_slow[i])) throw FieldError("k_slow", "needs every gain > 0");
  }
  if (!(u_max >= 0) || !std::isfinite(u_max)) throw FieldError("u_max", "must be >= 0");
  if (!(singular_tol >= 0) || !(singular_tol < 1))
    throw FieldError("singular_tol", "must be in [0, 1)");
}

Eigen::Vector2d CompositeParams::slow_gains(int k_joint, int n) const {
  if (k_slow.size() == 2) return k_slow.head<2>();
  // one pair per joint other than q1 and the centre, in joint order
  int slot = 0;
  for (int j = 1; j < n; ++j) {
    if (j == center) continue;
    if (j == k_joint) return k_slow.segment<2>(2 * slot);
    ++slot;
  }
  reject("slow_gains: joint " + std::to_string(k_joint) + " has no slow loop");
}

Eigen::VectorXcd monic_roots(const Eigen::VectorXd& c) {
  const Eigen::Index n = c.size();
  if (n == 0) return {};
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  C.bottomLeftCorner(n - 1, n - 1).setIdentity();
  C.col(n - 1) = -c;  // companion matrix: char. polynomial s^n + c[n-1] s^(n-1) + ... + c[0]
  return Eigen::EigenSolver<Eigen::MatrixXd>(C, false).eigenvalues();
}

Eigen::VectorXcd composite_predicted_poles(const CompositeParams& p, int n, double d11) {
  p.validate(n);
  if (!finite_positive(d11)) reject("composite_predicted_poles: d11 must be > 0");
  const double T = p.theta;
  Eigen::VectorXcd poles(2 * n);
  // s^4 + T K4 s^3 + T^2 K3 s^2 + T^3 K2 s + K1/d11 (coefficients from s^0 up)
  poles.head(4) =
      monic_roots(Eigen::Vector4d(p.k[0] / d11, T * T * T * p.k[1], T * T * p.k[2], T * p.k[3]));
  Eigen::Index at = 4;
  for (int j = 1; j < n; ++j) {
    if (j == p.center) continue;
    const Eigen::Vector2d g = p.slow_gains(j, n);
    poles.segment(at, 2) = monic_roots(Eigen::Vector2d(g[0], g[1]));
    at += 2;
  }
  return poles;
}

Eigen::Vector4d composite_placed_gain(const CompositeParams& p, double d11, double b1, double a1,
                                      double a3) {
  if (!finite_positive(d11)) reject("composite_placed_gain: d11 must be > 0");
  const double T = p.theta;
  const double c0 = p.k[0] / d11, c1 = T * T * T * p.k[1], c2 = T * T * p.k[2], c3 = T * p.k[3];
  const double alpha = -b1 * a1 / d11, gamma = -b1 * a3 / d11, delta = 1 / d11;
  const double det = delta + alpha * gamma;
  if (!(std::abs(det) > 1e-12 * std::abs(delta)))
    reject("the damped pivot makes the p loop uncontrollable at this target");
  const double g4 = c3 + alpha;
  const double g3 = c2 + alpha * g4;
  // g1 delta - alpha g2 = c0 and g1 gamma + g2 = c1 + alpha g3
  const double g2 = (delta * (c1 + alpha * g3) - gamma * c0) / det;
  const double g1 = (c0 + alpha * g2) / delta;
  return {g1, g2, g3, g4};
}

CompositeOutput composite_step(const CompositeParams& p, const CompositeInputs& in) {
  const Eigen::Index n = in.qd.size();
  if (n < 2 || in.q_err.size() != n || in.M.rows() != n || in.M.cols() != n ||
      in.bias.size() != n || in.h.size() != n || p.center < 1 || p.center >= n) {
    throw std::invalid_argument("composite_step: inconsistent sizes");
  }
  const int c = p.center;
  CompositeOutput out;
  out.qdd = Eigen::VectorXd::Zero(n);
  out.tau = Eigen::VectorXd::Zero(n - 1);

  // eq. (33): the fast sigma loop with the slow p term
  const double T = p.theta;
  if (in.w_gain.size() == 4) {
    out.w = -in.w_gain.dot(in.xi);
  } else {
    out.w = -p.k[0] * in.xi[0] - T * T * T * p.k[1] * in.xi[1] - T * T * p.k[2] * in.xi[2] -
            T * p.k[3] * in.xi[3];
  }

  // Theorem 2: slow linear loops on the actuated joints other than the centre
  double rest = in.h[0];  // h1 + sum_{k != c} h_k v_k
  for (Eigen::Index k = 1; k < n; ++k) {
    if (k == c) continue;
    const Eigen::Vector2d g = p.slow_gains(static_cast<int>(k), static_cast<int>(n));
    out.qdd[k] = -g[0] * in.q_err[k] - g[1] * in.qd[k];
    rest += in.h[k] * out.qdd[k];
  }

  // the centre joint carries w: solve eq. (51) for v_c
  double hc = in.h[c];
  out.h_ratio = std::abs(hc) / in.h_scale;
  const bool inputs_finite = in.xi.allFinite() && in.q_err.allFinite() && in.qd.allFinite() &&
                             in.M.allFinite() && in.bias.allFinite() && in.h.allFinite() &&
                             std::isfinite(out.w) && finite_positive(in.h_scale);
  const double tol = std::max(p.singular_tol, CompositeParams::kMinHRatio);
  out.singular = !inputs_finite || !(out.h_ratio >= tol) || hc == 0;
  if (out.singular) {
    if (p.on_singular == CompositeParams::OnSingular::stop || !inputs_finite) {
      out.qdd.setZero();
      return out;  // tau = 0; the caller stops
    }
    // saturate: the smallest admissible |h_c|, with h_c's sign (+ when it is exactly 0)
    const double floor = tol * in.h_scale;
    hc = std::signbit(hc) ? -floor : floor;
  }
  out.qdd[c] = (out.w - rest) / hc;

  // eq. (6): the passive joint's acceleration, then inverse dynamics for the torques
  double s = in.bias[0];
  for (Eigen::Index k = 1; k < n; ++k) s += in.M(0, k) * out.qdd[k];
  out.qdd[0] = -s / in.M(0, 0);
  const Eigen::VectorXd tau = in.M * out.qdd + in.bias;  // tau[0] = 0 up to rounding
  out.tau = tau.tail(n - 1);

  const double u_max = p.u_max > 0 ? p.u_max : CompositeParams::kMaxTorque;
  if (out.tau.cwiseAbs().maxCoeff() > u_max) {
    out.tau = out.tau.cwiseMax(-u_max).cwiseMin(u_max);
    out.saturated = true;
  }
  if (!out.tau.allFinite()) {  // cannot happen with finite inputs and h_c != 0; never pass NaN on
    out.tau.setZero();
    out.singular = true;
  }
  return out;
}

}  // namespace gymsim
