// The event-exact simulation loop: RK4 steps of the model's timestep, each
// checked for a crossing of the Poincaré section, which is then located to
// machine precision by re-integrating a fractional step from the saved
// pre-step state (root finding on the step length, not the nearest step).
//
//   (t, qpos, qvel, held ctrl) => one step => (t', qpos', qvel') [, crossing]
//
// The section is  q_j = level + 2 pi k  (any integer k) crossed in `direction`.
// On each located crossing the section joint is shifted by -2 pi k, so it stays
// near `level` (a hinge is 2 pi-periodic; the net shift is counted in
// revolutions()). Each Simulator owns a copy of the model, so it may change the
// copy's timestep for fractional steps; one Simulator per thread.
//
// Where the step goes on from a crossing (Crossings):
//   split    the step ends on the located crossing, which is the new origin of MuJoCo's
//            coordinates (the Poincaré map and its Jacobians, which start and end there)
//   observe  the crossing is located from the step's start and recorded, and the step goes on
//            to its whole length as MuJoCo takes it: the motion is that of a plain mj_step loop
//            whatever the section, for every integrator. The 2 pi shift is taken out of what
//            qpos() shows, not out of MuJoCo's coordinate. end_step_at_crossing() splits the
//            step after all, for a law whose pulse starts at the crossing.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "plugins/base/progress.h"
#include "plugins/mujoco/actuation.h"
#include "plugins/mujoco/control_binding.h"
#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {

struct Section {
  int joint = 0;         // index of the section coordinate (0: q1)
  double level = -M_PI;  // q_joint = level (mod 2 pi) [rad]
  int direction = +1;    // +1: crossed while q_joint increases, -1: decreases
  bool enabled = true;

  void validate(int n) const;  // throws FieldError
};

struct Crossing {
  double t = 0;
  Eigen::VectorXd qpos;  // located state; the section joint reduced to `level`
  Eigen::VectorXd qvel;
  double residual = 0;  // |q_joint - (level + 2 pi k)| of the located state [rad]
  int iterations = 0;   // fractional re-integrations it took
};

enum class StepStatus { ok, crossed, diverged };

enum class Crossings { split, observe };

class Simulator {
 public:
  Simulator(const mjModel* model, const Section& section, Crossings crossings = Crossings::split);
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Sets the state; throws std::invalid_argument on a wrong size or a non-finite value.
  void set_state(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel);

  // The held input (zero-order hold): torques of the actuated joints (actuation(): q2..qn of a
  // chain) [N m], saturated to the actuators' ranges and converted to ctrl. Inputs reach MuJoCo
  // only through the mjcb_control trampoline (mujoco/control_binding.h), which this simulator's
  // binding answers with that ctrl at every RK4 stage. Throws std::invalid_argument on a wrong
  // size or a non-finite entry.
  void set_torque(const Eigen::VectorXd& tau);
  // The torques the actuators apply for the held input, computed as MuJoCo does (gain, ctrl and
  // force clamps, gear): equal to qfrc_actuator of those joints after a step [N m].
  const Eigen::VectorXd& torque() const { return applied_; }
  // whether the held input lies outside the actuators' ranges (what torque() gives is then the
  // range's nearest): a comparison of the input with its saturation, not with torque(), whose
  // round trip through ctrl (τ / gear · gear) need not give τ back to the last bit
  bool saturates() const { return saturates_; }
  const Actuation& actuation() const { return actuation_; }
  // the controls (nu) that apply the held input, as the next step's stages will see them in ctrl
  const Eigen::VectorXd& held_ctrl() const { return ctrl_hold_; }

  // One step of min(timestep, t_limit - t); if the trajectory crosses the
  // section within it, the step ends exactly on the crossing (StepStatus::crossed,
  // see last_crossing()). A non-finite state or a MuJoCo reset gives
  // StepStatus::diverged and a message; the state is then left as it was before.
  // (Crossings::observe: the step goes on to its whole length, and last_crossing() is where
  // it crossed.)
  // The interrupt (set_interrupt) is polled first: what it throws stops the work there.
  StepStatus step(double t_limit = std::numeric_limits<double>::infinity());
  // After a step that crossed (Crossings::observe): ends it on the crossing instead, as a split
  // step would have (the state, the time and last_step() then are the crossing's).
  void end_step_at_crossing();

  // MuJoCo's position and velocity stages at the current state (mj_step1): mass matrix, bias
  // forces, centres of mass, ... for a law sampled once per step to read instead of
  // recomputing them (only those stages are current: qacc, actuator forces and ctrl are
  // still the previous step's). The next step() of a full timestep goes on from these
  // stages rather than starting mj_step afresh (same state to the bit:
  // tests/simulation_test.cc; mjcb_control is called once more than by mj_step, first with
  // the old input); a fractional step, set_state() or a crossing's re-integration starts
  // afresh. nullptr if MuJoCo's position or velocity check reset the data (a state beyond
  // its limits): the state is then put back, divergence() says why and the step must not
  // be taken.
  const mjData* begin_step();

  // polled before every step (base/progress.h), so work that steps this simulator (a run, a
  // shooting, a linearization's rollouts) stops within a step of an interrupt; empty: never
  void set_interrupt(Interrupt interrupt) { interrupt_ = std::move(interrupt); }

  const Crossing& last_crossing() const { return crossing_; }

  // The last step taken: its start state and the length actually integrated
  // (the fractional length for a step ending on a limit or a crossing).
  struct StepRecord {
    double t0 = 0, h = 0;
    Eigen::VectorXd qpos0, qvel0;
  };
  StepRecord last_step() const;
  const std::string& divergence() const { return divergence_; }

  double time() const { return d_->time; }
  // the section joint reduced as above (MuJoCo's own in data())
  Eigen::Map<const Eigen::VectorXd> qpos() const;
  Eigen::Map<const Eigen::VectorXd> qvel() const { return {d_->qvel, m_->nv}; }
  Eigen::Map<const Eigen::VectorXd> ctrl() const { return {d_->ctrl, m_->nu}; }
  long revolutions() const { return revolutions_; }
  double timestep() const { return dt_; }
  const mjModel* model() const { return m_.get(); }
  const mjData* data() const { return d_.get(); }
  const Section& section() const { return section_; }

  // Total mechanical energy (kinetic + potential) at the current state [J].
  double energy();

 private:
  struct Saved {
    double t = 0;
    Eigen::VectorXd qpos, qvel;  // MuJoCo's
    Eigen::VectorXd warmstart;   // the constraint solver's starting guess, which mj_step reads
    long shift = 0;
    double h = 0;  // length of the step that produced this state
  };
  // MuJoCo's state as mj_resetData leaves it (time, qpos0, zero qvel, act, ctrl, the warm starts
  // of qacc and of PGS's constraint forces, applied forces and userdata, mocap bodies at their
  // places, no warnings, an empty stack) without its clearing
  // of the whole arena, 10 MB for a 3-link chain (72 us, four RK4 steps, where a transverse
  // linearization sets a state before each of its steps): mj_step reads nothing else, so what
  // follows is the same to the bit (tests/simulation_test.cc)
  void reset_state();
  void save(Saved& s) const;
  void restore(const Saved& s);
  void refresh_view();
  bool advance(double h);  // one mj_step of length h; false on divergence
  void finish_step();      // the rest of mj_step after begin_step()
  void locate(const Saved& pre, double h, double target);

  ModelPtr m_;
  DataPtr d_;
  Section section_;
  Crossings crossings_;
  double dt_;
  Actuation actuation_;
  Eigen::VectorXd ctrl_hold_, applied_, saturated_;
  bool saturates_ = false;
  std::unique_ptr<ControlBinding> binding_;
  Saved pre_, trial_;
  Saved post_, located_;  // the whole step's end and its located crossing (observe)
  long shift_ = 0;        // 2 pi turns of the section joint in MuJoCo's coordinate, not in qpos()
  Eigen::VectorXd view_;  // qpos() while shift_ != 0
  Crossing crossing_;
  std::string divergence_;
  Interrupt interrupt_;
  long revolutions_ = 0;
  double last_h_ = 0;
  bool begun_ = false;      // begin_step() ran at the current state
  int begun_warnings_ = 0;  // MuJoCo's warning count before it
};

}  // namespace gymsim
