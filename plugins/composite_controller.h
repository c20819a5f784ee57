// Composite control in a run (paper 2, §4–5): the law of controllers/composite_law.h fed with
// the coordinates of plugins/composite_coordinates.h, sampled at every step (zero-order hold
// at the model's timestep, 1 kHz for the shipped models).
//
// Targets: a sequence of inverted postures (composite.targets: q2..qn of each, flattened),
// q1 of each computed so the centre of mass is straight above the pivot; target i is active
// on [i hold, (i+1) hold) and the last one for ever (paper 2, Fig. 12). Unset: the straight
// posture at the model's top angle (ChainInfo::top_angle: 0 for the chain convention, −π for
// the gymnast's handstand). q1 and the slow joints are compared with their targets modulo 2π
// (so q1 = π and q1 = −π are one handstand); the centre joint is not, because p is not
// 2π-periodic in q_c and wrapping it would make ξ1 jump (the Acrobot's transient from
// (0.4, 2.0) swings q2 through π and up to 7.9 rad before it comes back to 0).
// converged() compares every joint modulo 2π (a physical posture).
//
// Start-up checks (std::invalid_argument): the parameters (CompositeParams::validate), and the
// closed loop linearised at every target, computed numerically (central differences of
// (q, q̇) => (q̇, q̈) without the hold), must be stable; its eigenvalues are reported next to the
// predicted ones (composite_predicted_poles).
//
// Summary keys (controller_summary in summary.json): the gains, targets (each with its
// settle times for 1e-2 and 1e-6: the first sample after which |q − q*|∞ and |q̇|∞ stayed
// below), predicted and linearised poles, max_abs_u (and per joint), min_h_ratio, singular
// (and singular_time, singular_state, singular_h_ratio), singular_steps, saturated_steps.
// converged(): |q − q*|∞ < 1e-2 and |q̇|∞ < 1e-2 at the end, q* the target active then.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <vector>

#include "controllers/composite_law.h"
#include "plugins/composite_coordinates.h"
#include "plugins/controller.h"

namespace gymsim {

struct CompositeSettings {
  CompositeParams law;
  std::vector<Eigen::VectorXd> joint_targets;  // q2..qn of each target [rad]; empty: straight top
  double hold = 30;                            // [s] per target before the next

  static CompositeSettings from(const Scenario& scenario);  // composite.* parameters
};

// One target posture and its constants.
struct CompositeTarget {
  Eigen::VectorXd q;   // full posture, centre of mass over the pivot [rad]
  double p = 0;        // p(q*) [rad]
  double sigma_d = 0;  // σ̇(q*) = −G1(q*) (0 up to rounding) [N m]
};

CompositeTarget make_composite_target(CompositeCoordinates& coords, int center,
                                      const Eigen::VectorXd& joint_angles);

// The law's inputs at (q, q̇) for a target; q is mapped to the copy nearest the target first.
// With `stages` (MuJoCo's position and velocity stages at this q, q̇: Simulator::begin_step)
// the coordinates are read from them, else computed on coords' own mjData.
CompositeInputs composite_inputs(CompositeCoordinates& coords, int center,
                                 const CompositeTarget& target, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qd, CompositeValues* values = nullptr,
                                 const mjData* stages = nullptr);

// q̈ = M⁻¹((0, τ) − bias) for joint torques τ of q2..qn.
Eigen::VectorXd composite_qdd(const CompositeValues& v, const Eigen::VectorXd& tau);

// Jacobian of the continuous closed loop (q, q̇) => (q̇, q̈) at the target (2n x 2n),
// by central differences (step 1e-6; without torque limits). `xi_map` may alter the law's
// inputs first (tests use it to try the printed sign of ξ1).
Eigen::MatrixXd composite_closed_loop_jacobian(
    CompositeCoordinates& coords, const CompositeParams& params, const CompositeTarget& target,
    const std::function<void(CompositeInputs&)>& xi_map = {});

std::unique_ptr<Controller> make_composite_controller(const Scenario& scenario);

}  // namespace gymsim
