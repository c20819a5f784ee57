// Jacobians of the Poincaré map with pulse input (paper 1, eq. 16):
//   x(k+1) - xbar = A (x(k) - xbar) + B u(k),   A = dP/dx,  B = dP/du0,
// with u0 held for tau after each crossing (eq. 23).
//
// Section coordinates. On the section the section joint's angle is fixed
// (q1 = level), so gymsim's section coordinates are the other 2n-1 components
// z = (q2..qn, qd1..qdn) (for section.joint = 0). `full` keeps q1 as the paper
// does; its row of A is then zero (eigenvalue 0).
//
// Two independent routes for A:
//  * finite differences: central differences of rollouts of P, one column per
//    pair, in parallel (one Simulator, so one mjData, per thread; bit-identical
//    to the serial result). Step rule: h = state_step * max(1, |x_i|) for a
//    state, input_step for an input. The located crossing is accurate to
//    ~1e-14, so the rounding error of a column is ~1e-14 / h ~ 1e-9 and the
//    truncation error ~h^2 |P'''| ~ 1e-10: both far below the 1e-5 that a
//    halving of the steps is allowed to change.
//  * variational: the product Phi of per-step transition Jacobians along the
//    orbit, the last factor taken over the fractional step that ends on the
//    crossing, then corrected for the variable return time:
//    dP/dx0 = (I - f e_j^T / f_j) Phi, f = xdot at the image.
//    Each factor is a centred difference of one mj_step (step_transition_jacobian).
//    MuJoCo 2.2.2's mjd_transitionFD is not used: under RK4 its velocity
//    columns differ from the derivative of mj_step by ~6e-5 per 1 ms step
//    (1% of their off-identity part; it agrees exactly under Euler), which
//    compounds to ~1e-2 over a revolution. tests/linearize_test.cc shows it.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>

#include "plugins/base/command_doc.h"
#include "plugins/base/progress.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

struct LinearizeOptions {
  // pulse length [s], shorter than the return time (check_pulse_length); unset: kPulseSteps of
  // the model's steps (paper 1, sec. 5: 5 ms at its 1 ms)
  std::optional<double> tau;
  double state_step = 1e-5;  // finite-difference step for states (relative for |x| > 1)
  double input_step = 0.1;   // finite-difference step for inputs [N m]
  bool full = false;         // keep the section joint's angle (the paper's 2n coordinates)
  int threads = 0;           // rollout threads (0: one per core), see check_threads
  double max_time = 20;      // a rollout without a crossing by then fails [s]
  Interrupt interrupt;       // polled before every step of every rollout; empty: never
};

// The longest pulse [s]: a revolution of the paper's robots takes about 0.7 s.
inline constexpr double kMaxPulse = 1.0;
// The default pulse in model steps: paper 1's 5 ms at its 1 ms step, and as many steps of a
// model with a longer one (dm_control's 10 ms acrobot: 50 ms).
inline constexpr int kPulseSteps = 5;

// options.tau, or kPulseSteps of `timestep` where it is unset [s]
inline double pulse_length(const LinearizeOptions& options, double timestep) {
  return options.tau ? *options.tau : kPulseSteps * timestep;
}

// throws FieldError (`tau`) unless the pulse length tau is from one timestep of the model
// (a shorter pulse acts on a fraction of one step, and its B is ~0) to kMaxPulse
void check_pulse_length(double tau, double timestep);

// maps between full states x = (q, qd) and section coordinates z
struct SectionCoordinates {
  int n = 0;
  Section section;
  bool full = false;
  int size() const { return full ? 2 * n : 2 * n - 1; }
  Eigen::VectorXd to_z(const Eigen::VectorXd& x) const;
  Eigen::VectorXd to_x(const Eigen::VectorXd& z) const;  // section joint set to the level
  std::vector<std::string> names() const;                // "q2", ..., "qd1", ...
};

struct PoincareLinearization {
  SectionCoordinates coords;
  Eigen::VectorXd x;      // the state linearized at, (q, qd)
  Eigen::VectorXd image;  // P(x, 0) as a full state
  double return_time = 0;
  Eigen::MatrixXd A, B;         // in section coordinates
  Eigen::VectorXd input_steps;  // the input difference per joint: input_step, or half the
                                // actuator's room where that is less [N m]
  double tau = 0;               // the pulse length B is for [s]

  // coordinates, A, B, input_steps, eigenvalues (of A, largest modulus first), return_time, tau
  nlohmann::json to_json() const;
};

// A and B by central finite differences. x must lie on the section.
// Throws std::runtime_error when a rollout does not return.
PoincareLinearization linearize_poincare_map(const mjModel* m, const Section& section,
                                             const Eigen::VectorXd& x,
                                             const LinearizeOptions& options = {});

// d x(t+h) / d (qpos, qvel)(t) for one mj_step of length h with zero input, by
// centred differences (error ~ eps^2 |x'''| + 1e-16 / eps ~ 1e-10 for eps = 1e-6).
// Uses (and clobbers) d; restores m->opt.timestep.
Eigen::MatrixXd step_transition_jacobian(mjModel* m, mjData* d, const Eigen::VectorXd& qpos,
                                         const Eigen::VectorXd& qvel, double h, double eps = 1e-6);

// A by the variational route (see above), in the same coordinates.
Eigen::MatrixXd variational_poincare_jacobian(const mjModel* m, const Section& section,
                                              const Eigen::VectorXd& x,
                                              const LinearizeOptions& options = {});

// What `gymsim linearize` prints: the linearization's to_json(), and with `variational` also
// A_variational and relative_difference (|A_variational - A| / |A|).
nlohmann::json linearize_json(const mjModel* m, const Section& section, const Eigen::VectorXd& x,
                              const LinearizeOptions& options, bool variational);

// linearize: model, state, tau, input_step, full, threads, variational
const CommandDoc& linearize_doc();

}  // namespace gymsim
