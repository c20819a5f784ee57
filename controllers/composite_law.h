#pragma once

// Composite control of n-link chains passive at the pivot (paper 2, Zikmund, §4–5), on plain
// matrices. Eigen only; the transformed coordinates come from the plugin
// (plugins/control/composite/composite_coordinates.h), which computes them from MuJoCo's model.
//
// Coordinates (derived from the Lagrangian L = ½ q̇ᵀM(q)q̇ − V(q), kinetic symmetry in q1,
// u1 = 0; the printed lines of the paper are damaged and were not used alone):
//
//   σ  = ∂L/∂q̇1 = M₁ q̇                 (8)   first row of M times q̇
//   σ̇  = ∂L/∂q1 = −G1(q)                      (= −g M_tot x_com: horizontal COM offset)
//   σ̈  = −(∂G1/∂q) q̇
//   σ⃛  = −q̇ᵀ(∂²G1/∂q²)q̇ − (∂G1/∂q) q̈ = h1 + Σ_{k≥2} h_k v_k          (51), v_k = q̈_k
//   p  = q1 + ∫₀^{q_c} d1c/d11 dq_c           (10)  c: the centre joint
//   ṗ  = σ/d11 + Σ_{k≠1,c} β_k q̇_k            (11)
//
// with ξ = (p − p*, σ, σ̇ − σ̇*, σ̈) relative to the target posture q* (centre of mass over the
// pivot, so σ* = σ̇* = σ̈* = 0). In the collocated form (6) q̈1 = −(Σ_{k≥2} d1k v_k + bias1)/d11,
// hence h1 = −q̇ᵀ(∂²G1/∂q²)q̇ + (∂G1/∂q1) bias1/d11 and h_k = (∂G1/∂q1) d1k/d11 − ∂G1/∂q_k.
//
// The law (one evaluation per sample, held over the step by the caller):
//
//   w   = −K1 ξ1 − Θ³K2 ξ2 − Θ²K3 ξ3 − Θ K4 ξ4                           (33)
//   v_k = −K_k1 (q_k − q_k*) − K_k2 q̇_k    for every actuated k ≠ c     (Theorem 2, slow)
//   v_c = (w − h1 − Σ_{k≠c} h_k v_k) / h_c                              (51) solved for v_c
//   q̈1  = −(Σ_{k≥2} d1k v_k + bias1)/d11,  τ = M q̈ + bias  (rows 2..n; row 1 is 0 by
//          construction: u1 = 0 is never commanded, the chain has no actuator there)
//
// Linearised at the target the closed loop is triangular: the slow joints obey
// q̈_k = −K_k1 q_k − K_k2 q̇_k, and ξ obeys ξ̇1 = ξ2/d11 + (terms in the slow q̇_k), ξ̇2 = ξ3,
// ξ̇3 = ξ4, ξ̇4 = w. Its spectrum is therefore the roots of
//   s⁴ + ΘK4 s³ + Θ²K3 s² + Θ³K2 s + K1/d11      and of  s² + K_k2 s + K_k1 (each slow joint),
// computed by composite_predicted_poles(). The sign matters: the paper's eq. (15)/(30)
// ξ̇1 = +ξ2/d11 (which p of eq. (10) satisfies) with K1 > 0 gives the constant term +K1/d11;
// eq. (48)'s printed ξ̇1 = −ξ2/d11, or Example 2's printed p (= q1 − ∫ d12/d11 dq2, the
// integral's sign flipped), turn it negative and the loop unstable (a real pole > 0). The
// quartic is Hurwitz iff s³ + K4s² + K3s + K2 is (K1 > 0) and
// Θ⁴ K2 (K3K4 − K2) > K4² K1/d11 ("Θ sufficiently large" of Theorem 1, made explicit).
//
// Known limits: the law divides by h_c. Where |h_c| is small (relative to g M_tot reach)
// the transformation is singular (the map (q1, q_c) → (p, σ̇) has Jacobian determinant h_c)
// and the input unbounded; the law then flags `singular` and either asks to stop or saturates
// (CompositeParams::on_singular). Only local stability is proved (Theorem 1, 2); the slow
// loops must be slower than the σ loop. The p loop is the slow one (its pole is near
// −K1/(d11 Θ³ K2)), so convergence takes tens of seconds with the paper's gains.
#include <Eigen/Dense>

#include <string>

namespace gymsim {

// Gains and options of the composite law (paper 2, eq. 33 and Theorem 2).
struct CompositeParams {
  enum class OnSingular { stop, saturate };
  double theta = 3.0;  // Θ [1], > 0: time-scale factor of the fast σ loop (Fig. 7: 2.8, 3, 3.2)
  // K1 [N m/(s² rad)], K2 [1/s³], K3 [1/s²], K4 [1/s] (w in N m/s², Θ dimensionless); K1 > 0
  // and s³ + K4 s² + K3 s + K2 Hurwitz
  Eigen::Vector4d k{200, 6, 12, 8};
  int center = 1;  // 0-based index of the centre joint that carries w, 1..n−1 (1: q2)
  // K_k1 [1/s²], K_k2 [1/s], both > 0, for every actuated joint but the centre: two values
  // (shared) or 2(n − 2) (one pair per joint, in joint order)
  Eigen::VectorXd k_slow = Eigen::Vector2d(1, 2);
  double u_max = 0;  // per-joint torque limit [N m] (0: none); torques are clipped to ±u_max
  // [1], |h_c| / h_scale below which the state counts as singular (never below kMinHRatio)
  double singular_tol = 1e-2;
  // Whatever singular_tol says, |h_c| / h_scale below kMinHRatio counts as singular, and no
  // torque beyond kMaxTorque is commanded: a smaller h_c would give torques MuJoCo rejects.
  static constexpr double kMinHRatio = 1e-6, kMaxTorque = 1e9;
  // stop (flag and command zero, the caller stops the run) or saturate (use h_c =
  // ±singular_tol·h_scale, then the torque limit, and keep going)
  OnSingular on_singular = OnSingular::stop;

  // Throws FieldError (naming the field) for a chain of n links.
  void validate(int n) const;
  // K_k1, K_k2 of joint k (0-based, k ≠ 0, k ≠ center).
  Eigen::Vector2d slow_gains(int k, int n) const;
};

// "stop" or "saturate"
const char* to_string(CompositeParams::OnSingular on_singular);

// True iff s³ + K4 s² + K3 s + K2 is Hurwitz (Routh: K4 > 0, K2 > 0, K4 K3 > K2).
bool composite_hurwitz(double K2, double K3, double K4);

// Roots of a real monic polynomial sⁿ + c[n−1] sⁿ⁻¹ + ... + c[0] (companion matrix).
Eigen::VectorXcd monic_roots(const Eigen::VectorXd& c);

// The predicted spectrum of the closed loop linearised at the target (see the class comment):
// the four roots of the ξ quartic with d11 = d11(q*), then a pair per slow joint (2n values).
Eigen::VectorXcd composite_predicted_poles(const CompositeParams& params, int n, double d11);

// The gains of w = −g·ξ that give the ξ loop the quartic of eq. (33) when the pivot is damped.
// With damping b1 on q1 the law's ξ2 is σ_b = σ + b1 (q1 − q1*) (the chain of derivatives then
// keeps its form), and ṗ = σ/d11 = (σ_b − b1 Δq1)/d11, where near the target
// Δq1 = a1 ξ1 + a3 ξ3 (the slow joints held). The loop ξ̇1 = αξ1 + δξ2 + γξ3, ξ̇2 = ξ3, ξ̇3 = ξ4,
// ξ̇4 = w (α = −b1 a1/d11, γ = −b1 a3/d11, δ = 1/d11) has the characteristic polynomial
//   s⁴ + (g4 − α)s³ + (g3 − αg4)s² + (g1γ + g2 − αg3)s + (g1δ − αg2),
// matched to s⁴ + ΘK4 s³ + Θ²K3 s² + Θ³K2 s + K1/d11. b1 = 0 gives (K1, Θ³K2, Θ²K3, ΘK4).
// Throws std::invalid_argument where δ + αγ = 0 (the damped loop cannot be placed).
Eigen::Vector4d composite_placed_gain(const CompositeParams& params, double d11, double b1,
                                      double a1, double a3);

// What the law needs at one sampled state (computed by the plugin from the model).
struct CompositeInputs {
  Eigen::Vector4d xi;      // (p − p*, σ, σ̇ − σ̇*, σ̈) [rad, kg m²/s, N m, N m/s]
  Eigen::VectorXd q_err;   // q − q*, each wrapped to [−π, π] [rad] (n)
  Eigen::VectorXd qd;      // q̇ [rad/s] (n)
  Eigen::MatrixXd M;       // mass matrix [kg m²] (n × n)
  Eigen::VectorXd bias;    // C q̇ + G [N m] (n)
  Eigen::VectorXd h;       // σ⃛ = h(0) + Σ_{k≥1} h(k) q̈_k [N m/s², N m] (n)
  double h_scale = 1;      // g M_tot reach [N m], what singular_tol is relative to
  Eigen::VectorXd w_gain;  // empty: w of eq. (33); else w = −w_gain·ξ (composite_placed_gain)
};

struct CompositeOutput {
  double w = 0;            // eq. (33) [N m/s²]
  Eigen::VectorXd qdd;     // commanded q̈ (q̈1 from the passive constraint) [rad/s²] (n)
  Eigen::VectorXd tau;     // joint torques of q2..qn [N m] (n − 1), clipped if u_max > 0
  double h_ratio = 0;      // |h_c| / h_scale
  bool singular = false;   // h_ratio < singular_tol (or a non-finite input)
  bool saturated = false;  // a torque was clipped to ±u_max (or ±kMaxTorque)
};

// One evaluation of the law. Never returns a non-finite torque: a singular or non-finite
// input with on_singular = stop gives τ = 0 and singular = true.
// Throws std::invalid_argument on inconsistent sizes.
CompositeOutput composite_step(const CompositeParams& params, const CompositeInputs& in);

}  // namespace gymsim
