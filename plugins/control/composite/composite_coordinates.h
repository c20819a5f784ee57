// The transformed coordinates of composite control (paper 2, §3–4) for any planar chain
// passive at the pivot, from MuJoCo's own quantities (mass matrix, bias forces, subtree
// centres of mass, joint anchors), evaluated on a private mjData or read from a Simulator's
// stages at the start of a step. ∂G1/∂q_k works out as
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
//   ∂G1/∂q_k = g M_tot e·∂P_1/∂q_k = g M_k e·(a × (P_k − c_k)) = −g M_k up·(P_k − c_k)
//   σ̈   = −(∂G1/∂q) q̇
//   σ⃛   = −q̇ᵀ(∂²G1/∂q²)q̇ − (∂G1/∂q) q̈,   q̈ = M⁻¹(Bτ − bias)
//
// The second derivatives are derived, not differenced: a point p moved by joints i, j has
// ∂²p/∂q_i∂q_j = a × (a × (p − c_max(i,j))), so with e ⊥ a
//   −q̇ᵀ(∂²G1/∂q²)q̇ = Σ_k G_k (Ω_k² − Ω_{k−1}²),   Ω_k = q̇_1 + ... + q̇_k (link k's rate).
// (tests/composite_test.cc checks G against qfrc_bias at q̇ = 0, ∂G1/∂q against central
// differences of G, and this term against central differences of ∂G1/∂q.)
// Hence α = −(∂G1/∂q) M⁻¹ B (1 × nu, actuator order), β = Σ_k G_k(Ω_k² − Ω_{k−1}²) +
// (∂G1/∂q) M⁻¹ bias, and in the collocated coordinates v_k = q̈_k (eq. 6, 51)
//   h1 = Σ_k G_k(Ω_k² − Ω_{k−1}²) + (∂G1/∂q1) bias1/d11,   h_k = (∂G1/∂q1) d1k/d11 − ∂G1/∂q_k.
//
// p (eq. 10) with centre joint c: p = q1 + ∫₀^{q_c} d1c/d11 dτ (the other joints held), in
// closed form: for parallel hinges d11 and d1c are A + 2W, B + W with W a sinusoid in q_c, so
// the integrand is 1/2 + const/(a + r cos) (derivation at integral(); tests/composite_test.cc
// checks it against Gauss–Legendre quadrature of MuJoCo's mass matrix and Example 2). Its rate
// ṗ = σ/d11 + Σ_{k≠1,c} β_k q̇_k (eq. 11) with β_k = ∂/∂q_k ∫₀^{q_c} d1c/d11 dτ − d1k/d11 (eq. 12),
// the derivative by central differences of the closed form (step 1e-5 rad, error ~1e-10).
//
// Cost: evaluate(q, q̇) is the position and velocity stages of one mj_forward (kinematics,
// COM, CRB, COM velocities, RNE) and an n x n LDLT; evaluate(at, q) reuses stages someone
// else computed (the run loop's: no MuJoCo pass of its own); p adds a few trig calls.
//
// Passive forces (MuJoCo's qfrc_passive: joint damping b, springs k about springref; armature is
// in M) enter as a force: bias below is qfrc_bias − qfrc_passive, so τ = M q̈ + bias is the
// torque the motors must give. On the passive pivot they change the chain of σ: Lagrange's
// equation of q1 is σ̇ = −G1 − k1(q1 − q1_ref) − b1 q̇1, and the damping term would put q̈1 (so
// τ) into σ̈. With σ_b = σ + b1 q1 the chain keeps its form with G~1 = G1 + k1(q1 − q1_ref):
//   σ̇_b = −G~1,  σ̈_b = −(∂G~1/∂q) q̇,  σ⃛_b = −q̇ᵀ(∂²G1/∂q²)q̇ − (∂G~1/∂q) q̈,
// which sigma_d, sigma_dd, alpha, beta and h are; sigma stays the momentum σ. The law's ξ2 is
// then σ_b (composite_inputs), and ṗ = σ/d11 = (σ_b − b1 Δq1)/d11 couples back into ξ1, which
// the placed gains of composite_placed_gain (controllers/composite_law.h) undo, so the ξ loop
// keeps the designed quartic.
// Not thread-safe (one private mjData); one instance per controller or thread.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {

struct CompositeValues {
  Eigen::MatrixXd M;         // mass matrix [kg m^2] (n x n)
  Eigen::VectorXd bias;      // qfrc_bias − qfrc_passive = C q̇ + G − passive [N m] (n)
  Eigen::VectorXd G;         // gravity torques dV/dq [N m] (n)
  Eigen::RowVectorXd dG1;    // ∂G1/∂q [N m/rad] (1 x n)
  double sigma = 0;          // ∂L/∂q̇1 [kg m^2/s]
  double sigma_d = 0;        // σ̇_b = −G~1 (σ̇ = −G1 without passive forces on q1) [N m]
  double sigma_dd = 0;       // σ̈_b [N m/s]
  double quadratic = 0;      // −q̇ᵀ(∂²G1/∂q²)q̇ [N m/s^2]
  Eigen::RowVectorXd alpha;  // σ⃛_b = α τ + β: α [1/s^2] (1 x n−1, joint torques of q2..qn)
  double beta = 0;           // [N m/s^2]
  Eigen::VectorXd h;         // σ⃛ = h(0) + Σ_{k≥1} h(k) q̈_k [N m/s^2, N m] (n)
  double p = 0;              // eq. (10) [rad], when evaluate() is given a centre joint
  double sigma_ddd(const Eigen::VectorXd& tau) const { return alpha.dot(tau) + beta; }
};

class CompositeCoordinates {
 public:
  // Copies the model; throws std::invalid_argument if it is not a chain (mujoco/chain.h)
  // or has no gravity.
  explicit CompositeCoordinates(const mjModel* m);

  const ChainInfo& chain() const { return chain_; }
  int n() const { return chain_.n; }
  // g M_tot reach [N m]: the scale of ∂G1/∂q, what singular tolerances are relative to
  double h_scale() const { return h_scale_; }
  // the pivot's damping b1 [N m s/rad] (0 with passive forces disabled)
  double pivot_damping() const { return damping_; }
  double pivot_stiffness() const { return stiffness_; }  // k1 [N m/rad]

  // Everything at (q, q̇); p too when `center` (1..n-1) is given (0: p left 0). Sizes n.
  CompositeValues evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int center = 0);
  // The same from MuJoCo's position and velocity stages already computed in `at` for the
  // same model (a Simulator's mjData at the start of a step: Simulator::begin_step) at its
  // qpos, qvel; `q` is that qpos with whole turns of q1 and the slow joints shifted as the
  // caller wants them in p (the stages themselves are 2 pi-periodic).
  CompositeValues evaluate(const mjData& at, const Eigen::VectorXd& q, int center = 0);

  // eq. (10) with centre joint `center` (1..n-1) [rad]
  double p(const Eigen::VectorXd& q, int center);
  // eq. (12): β_k for every joint (0 for q1 and the centre), so ṗ = σ/d11 + β·q̇ [1]
  Eigen::VectorXd p_rate_coefficients(const Eigen::VectorXd& q, int center);

  // The inverted posture with joint angles q2..qn = `joints` and q1 chosen so the centre of
  // mass is straight above the pivot (G1 = 0, centre of mass up), near chain().top_angle.
  Eigen::VectorXd balanced_posture(const Eigen::VectorXd& joints);

  // horizontal offset of the centre of mass from the pivot, e·(P_1 − c_1) [m]
  double com_offset(const Eigen::VectorXd& q);
  // the centre of mass Jacobian's horizontal row e·J_com [m/rad] (1 x n)
  Eigen::RowVectorXd com_offset_jacobian(const Eigen::VectorXd& q);

 private:
  void set_position(const Eigen::VectorXd& q);
  void check_center(int center) const;
  // kinematics, COM, CRB and the dense mass matrix at q (row-major into dense_)
  void position_stages(const Eigen::VectorXd& q);
  // G_k and ∂G1/∂q_k from the subtree centres of mass and joint anchors in `at`
  void gravity_rows(const mjData& at, Eigen::VectorXd& G, Eigen::RowVectorXd& dG1) const;
  // ∫₀^{q_c} d1c/d11 dτ from the kinematics in `at` and its d11, d1c (q_c = qc there)
  double integral(const mjData& at, double d11, double d1c, int center, double qc) const;

  ModelPtr m_;
  DataPtr d_;
  ChainInfo chain_;
  Eigen::Vector3d e_, up_;  // horizontal in-plane axis and up
  double g_ = 0, mass_ = 0, h_scale_ = 0;
  double stiffness_ = 0, spring_ref_ = 0;  // the pivot's spring [N m/rad], [rad]
  double damping_ = 0;                     // the pivot's damping [N m s/rad]
  std::vector<mjtNum> dense_;              // mj_fullM buffer (row-major n x n)
};

}  // namespace gymsim
