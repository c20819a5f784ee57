// The transformed coordinates of composite control (paper 2, §3–4) for any planar chain
// passive at the pivot, from MuJoCo's own quantities (mass matrix, bias forces, subtree
// centres of mass and their Jacobian), evaluated on a private mjData. ∂G1/∂q_k works out as
// −g M_k (height of P_k above c_k), so α = 0 wherever every such height vanishes (all links
// horizontal through the pivot: the Acrobot's (π/2, 0) of paper 2, Fig. 6).
//
//   (q, q̇) => M, bias, G, ∂G1/∂q, σ, σ̇, σ̈, σ⃛ = ατ + β = h1 + Σ h_k q̈_k;   q => p
//
// Derivation (chain with one hinge axis a ⊥ gravity; up = −g⃗/|g|, e = up × a the horizontal
// in-plane axis; c_k the anchor of joint k, M_k and P_k the mass and centre of mass of the
// links from k outwards; all 0-based in the code, 1-based here as in the paper):
//
//   G_k = ∂V/∂q_k = g M_k e·(P_k − c_k)              (checked against qfrc_bias at q̇ = 0)
//   σ   = M₁ q̇,    σ̇ = −G1 = −g M_tot e·(P_1 − c_1)  (kinetic symmetry, u1 = 0)
//   ∂G1/∂q = g M_tot e·J_com      (J_com: mj_jacSubtreeCom of link 1, 3 × n)
//   σ̈   = −(∂G1/∂q) q̇
//   σ⃛   = −q̇ᵀ(∂²G1/∂q²)q̇ − (∂G1/∂q) q̈,   q̈ = M⁻¹(Bτ − bias)
//
// The second derivatives are derived, not differenced: a point p moved by joints i, j has
// ∂²p/∂q_i∂q_j = a × (a × (p − c_max(i,j))), so with e ⊥ a
//   −q̇ᵀ(∂²G1/∂q²)q̇ = Σ_k G_k (Ω_k² − Ω_{k−1}²),   Ω_k = q̇_1 + ... + q̇_k (link k's rate).
// (tests/composite_test.cc checks it against central differences of MuJoCo's COM Jacobian.)
// Hence α = −(∂G1/∂q) M⁻¹ B (1 × nu, actuator order), β = Σ_k G_k(Ω_k² − Ω_{k−1}²) +
// (∂G1/∂q) M⁻¹ bias, and in the collocated coordinates v_k = q̈_k (eq. 6, 51)
//   h1 = Σ_k G_k(Ω_k² − Ω_{k−1}²) + (∂G1/∂q1) bias1/d11,   h_k = (∂G1/∂q1) d1k/d11 − ∂G1/∂q_k.
//
// p (eq. 10) with centre joint c: p = q1 + ∫₀^{q_c} d1c/d11 dτ (the other joints held), by
// Gauss–Legendre quadrature, 8 nodes on panels of at most 0.5 rad, whole turns of q_c as
// multiples of one turn's integral (the integrand is analytic and 2π-periodic; 2e-15 against
// Example 2's closed form for |q2| < 3π). Its rate
// ṗ = σ/d11 + Σ_{k≠1,c} β_k q̇_k (eq. 11) with β_k = ∂/∂q_k ∫₀^{q_c} d1c/d11 dτ − d1k/d11 (eq. 12),
// the derivative by central differences of the quadrature (step 1e-5 rad, error ~1e-10).
//
// Not thread-safe (one private mjData); one instance per controller or thread. Assumes no
// passive forces (damping, springs) — the shipped models have none.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "plugins/chain.h"
#include "plugins/mujoco_handles.h"

namespace gymsim {

struct CompositeValues {
  Eigen::MatrixXd M;         // mass matrix [kg m^2] (n x n)
  Eigen::VectorXd bias;      // qfrc_bias = C q̇ + G [N m] (n)
  Eigen::VectorXd G;         // gravity torques dV/dq [N m] (n)
  Eigen::RowVectorXd dG1;    // ∂G1/∂q [N m/rad] (1 x n)
  double sigma = 0;          // ∂L/∂q̇1 [kg m^2/s]
  double sigma_d = 0;        // σ̇ = −G1 [N m]
  double sigma_dd = 0;       // σ̈ [N m/s]
  double quadratic = 0;      // −q̇ᵀ(∂²G1/∂q²)q̇ [N m/s^2]
  Eigen::RowVectorXd alpha;  // σ⃛ = α τ + β: α [1/s^2] (1 x nu, actuator order)
  double beta = 0;           // [N m/s^2]
  Eigen::VectorXd h;         // σ⃛ = h(0) + Σ_{k≥1} h(k) q̈_k [N m/s^2, N m] (n)
  double sigma_ddd(const Eigen::VectorXd& tau) const { return alpha.dot(tau) + beta; }
};

class CompositeCoordinates {
 public:
  // Copies the model; throws std::invalid_argument if it is not a chain (plugins/chain.h)
  // or has no gravity.
  explicit CompositeCoordinates(const mjModel* m);

  const ChainInfo& chain() const { return chain_; }
  int n() const { return chain_.n; }
  // g M_tot reach [N m]: the scale of ∂G1/∂q, what singular tolerances are relative to
  double h_scale() const { return h_scale_; }

  // Everything at (q, q̇) but p. Sizes n.
  CompositeValues evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

  // eq. (10) with centre joint `center` (1..n-1) [rad]
  double p(const Eigen::VectorXd& q, int center);
  // eq. (12): β_k for every joint (0 for q1 and the centre), so ṗ = σ/d11 + β·q̇ [1]
  Eigen::VectorXd p_rate_coefficients(const Eigen::VectorXd& q, int center);

  // The inverted posture with joint angles q2..qn = `joints` and q1 chosen so the centre of
  // mass is straight above the pivot (G1 = 0, centre of mass up), near chain().top_angle.
  Eigen::VectorXd balanced_posture(const Eigen::VectorXd& joints);

  // horizontal offset of the centre of mass from the pivot, e·(P_1 − c_1) [m]
  double com_offset(const Eigen::VectorXd& q);
  // the centre of mass Jacobian's horizontal row e·J_com [m/rad] (1 x n), from MuJoCo
  Eigen::RowVectorXd com_offset_jacobian(const Eigen::VectorXd& q);

 private:
  void set_position(const Eigen::VectorXd& q);
  // the dense mass matrix at q with q_center = angle (position stages only; row-major)
  const std::vector<mjtNum>& mass_matrix(const Eigen::VectorXd& q, int center, double angle);
  // e.J_com at the position already computed in d_
  Eigen::RowVectorXd horizontal_jacobian_row();
  double integrand(const Eigen::VectorXd& q, int center, double angle);  // d1c/d11 at q_c = angle
  double integral(const Eigen::VectorXd& q, int center);                 // ∫₀^{q_c} d1c/d11

  ModelPtr m_;
  DataPtr d_;
  ChainInfo chain_;
  Eigen::Vector3d e_, up_;  // horizontal in-plane axis and up
  double g_ = 0, mass_ = 0, h_scale_ = 0;
  std::vector<mjtNum> dense_;  // mj_fullM buffer (row-major n x n)
  std::vector<mjtNum> jac_;    // mj_jacSubtreeCom buffer (3 x n, row-major)
};

}  // namespace gymsim
