// Composite control's start-up (paper 2, §4–5): the targets, the law's inputs at a state, and
// the closed loop linearised at every target, which must be stable.
//
// Targets: a sequence of inverted postures (`targets`: q2..qn of each, flattened), q1 of each
// computed so the centre of mass is straight above the pivot; target i is active on
// [i hold, (i+1) hold) and the last one for ever (paper 2, Fig. 12). None given: the straight
// posture at the model's top angle (ChainInfo::top_angle: 0 for the chain convention, −π for
// the gymnast's handstand). q1 and the slow joints are compared with their targets modulo 2π
// (so q1 = π and q1 = −π are one handstand); the centre joint is not, because p is not
// 2π-periodic in q_c and wrapping it would make ξ1 jump (the Acrobot's transient from
// (0.4, 2.0) swings q2 through π and up to 7.9 rad before it comes back to 0).
//
// The start-up check (std::invalid_argument): the closed loop at every target, sampled and held
// over the model's step and linearised numerically (composite_sampled_poles), must be stable;
// its eigenvalues are kept next to the predicted ones (composite_predicted_poles) and those of
// the continuous loop (composite_closed_loop_jacobian).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "controllers/composite_law.h"
#include "plugins/control/composite/composite_coordinates.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// The settings of a composite-control run: the parameters composite.* (their meaning is in the
// table of composite_module.cc, docs/parameters.md).
struct CompositeSettings {
  CompositeParams law;      // the gains and options of eq. (33) and Theorem 2
  int center_joint = 0;     // the centre joint asked for, 1..n-1; 0: chosen (composite_module.cc)
  Eigen::VectorXd targets;  // q2..qn of each target, flattened [rad]; empty: straight up
  double hold = 30;         // [s]

  // the targets one posture each (q2..qn); throws std::invalid_argument unless the flattened
  // list holds whole postures of a chain of n links
  std::vector<Eigen::VectorXd> joint_targets(int n) const;
  void validate(int n) const;  // throws std::invalid_argument naming the parameter
};

// The time scale of a chain balanced straight upright: omega2 = g M c / d11, the square of the
// rate at which it falls (c the height of its centre of mass above the pivot, d11 its inertia
// about the pivot; 5.886 /s^2 for the point-mass Acrobot of paper 2, d11 = 5 kg m^2).
struct CompositeScale {
  double omega2 = 0;  // [1/s^2]
  double d11 = 0;     // [kg m^2]
};
CompositeScale composite_scale(CompositeCoordinates& coords);

// Paper 2's gains for its point-mass Acrobot (m = l = 1, Fig. 7: Theta = 3, K = (200, 6, 12, 8);
// slow gains (1, 2)) carried to a chain of scale s: with lambda = sqrt(s.omega2 / 5.886),
// Theta = 3 lambda, K1 = 200 lambda^4 s.d11 / 5, K2..K4 as they are, slow gains (lambda^2,
// 2 lambda). The quartic s^4 + Theta K4 s^3 + Theta^2 K3 s^2 + Theta^3 K2 s + K1/d11 then has
// the Acrobot's roots times lambda, and so has each slow pair: the loops run at the chain's own
// pace (a chain that falls twice as fast is caught twice as fast).
void scale_composite_gains(const CompositeScale& s, bool theta, bool k, bool k_slow,
                           CompositeParams& law);

// q − target, each component wrapped to [−π, π] [rad]
Eigen::VectorXd angle_error(const Eigen::VectorXd& q, const Eigen::VectorXd& target);

// One target posture and its constants.
struct CompositeTarget {
  Eigen::VectorXd q;       // full posture, centre of mass over the pivot [rad]
  double p = 0;            // p(q*) [rad]
  double sigma_d = 0;      // σ̇(q*) = −G1(q*) (0 up to rounding) [N m]
  double damping = 0;      // the pivot's damping b1: ξ2 = σ + b1 (q1 − q1*) [N m s/rad]
  Eigen::VectorXd w_gain;  // composite_placed_gain where b1 > 0 (empty: eq. 33 as printed)
};

// The balanced posture with joint angles q2..qn = joint_angles and its constants for `law`.
CompositeTarget make_composite_target(CompositeCoordinates& coords, const CompositeParams& law,
                                      const Eigen::VectorXd& joint_angles);

// The law's inputs at (q, q̇) for a target; q is mapped to the copy nearest the target first.
// With `stages` (MuJoCo's position and velocity stages at this q, q̇: Simulator::begin_step)
// the coordinates are read from them, else computed on coords' own mjData; `values`, if
// given, receives them.
CompositeInputs composite_inputs(CompositeCoordinates& coords, int center,
                                 const CompositeTarget& target, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qd, CompositeValues* values = nullptr,
                                 const mjData* stages = nullptr);

// q̈ = M⁻¹((0, τ) − bias) for joint torques τ of q2..qn.
Eigen::VectorXd composite_qdd(const CompositeValues& v, const Eigen::VectorXd& tau);

// Jacobian of the continuous closed loop (q, q̇) => (q̇, q̈) at the target (2n x 2n), by
// central differences (step 1e-6; without torque limits).
Eigen::MatrixXd composite_closed_loop_jacobian(CompositeCoordinates& coords,
                                               const CompositeParams& params,
                                               const CompositeTarget& target);

// The closed loop as the model runs it, linearised at the target: the law sampled at the start
// of each step and held over one model step (its timestep, integrator and passive forces), the
// one-step map (q, q̇) => (q, q̇)' by central differences (step 1e-6), its eigenvalues μ given as
// s = log(μ)/h [1/s], comparable with the continuous poles (the same for h -> 0).
Eigen::VectorXcd composite_sampled_poles(const mjModel* m, CompositeCoordinates& coords,
                                         const CompositeParams& params,
                                         const CompositeTarget& target);

// A target with its linearised closed loop.
struct CompositeStage {
  CompositeTarget target;
  Eigen::VectorXcd predicted;   // composite_predicted_poles at the target (the continuous law
                                // of eq. 33 on a chain without passive forces) [1/s]
  Eigen::VectorXcd linearized;  // eig of composite_closed_loop_jacobian (continuous law, the
                                // model's passive forces) [1/s]
  Eigen::VectorXcd sampled;     // composite_sampled_poles: what a run's decay follows [1/s]
};

struct CompositeDesign {
  CompositeSettings settings;
  std::vector<CompositeStage> stages;  // one per target, in order
  double timestep = 0;                 // the model's step, the law's sample period [s]

  // the index of the target active at time t
  size_t stage_at(double t) const;
};

// Validates the settings and checks every target's sampled loop on model m (the one coords was
// made from); throws std::invalid_argument naming what to change when one is not stable.
CompositeDesign design_composite(const mjModel* m, CompositeCoordinates& coords,
                                 const CompositeSettings& settings);

}  // namespace gymsim
