// The closed loop: a model, its Poincaré section and a control law (sim/control_law.h), stepped
// from a start to a duration on the event-exact simulator, with observers fed along the way.
//
//   (model, section, start, settings, law) => steps, crossings, samples => RunResult
//
// Each step is the model's timestep, shortened to end exactly where a pulse ends or the run
// ends. A crossing of the section is located within its step and recorded; the step still ends
// where MuJoCo's would (the motion is a plain mj_step loop's, whatever the section and the
// integrator), unless a section law's pulse starts there: only that step is split at the
// crossing (RunResult::split_steps). A section law is asked at every crossing; a step law is
// sampled at the start of every step. Observers (RunObserver) see every trajectory sample,
// step, law output and crossing: the run files, the pictures and the laws' own reports are all
// observers, so one loop serves every tool.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/sim/control_law.h"
#include "plugins/sim/run_status.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// One Poincaré crossing, as sections.csv records it.
struct SectionRecord {
  long k = 0;                  // crossing number, 1 for the first
  double t = 0;                // located crossing time [s]
  Eigen::VectorXd qpos, qvel;  // located state (section joint reduced to the level)
  Eigen::VectorXd u;           // joint torques applied from this crossing on [N m]
  double step_norm = 0;        // |x(k) - x(k-1)| over (q, qd); NaN for k = 1
  bool active = false;         // the section law acted
  bool saturated = false;      // the section law clipped an input
  Eigen::VectorXd log;         // the section law's extra columns (SectionLaw::log_names())
};

// Crossing k's record (k, t, the located state) and its step_norm against `previous`, the last
// section state (q, qd; empty before the first crossing), which then becomes this one's. The
// closed loop and a program's own loop (embed/) keep their crossings so.
SectionRecord section_record(long k, const Crossing& x, Eigen::VectorXd& previous);

// One step of the loop, for observers that watch every step (the pictures).
struct MotionStep {
  double t0 = 0, t1 = 0;                    // start and end of the step [s]
  Eigen::VectorXd qpos0, qvel0;             // state at t0 (section joint as simulated)
  Eigen::VectorXd qpos1, qvel1;             // state at t1 (after a crossing: reduced by its turn)
  Eigen::VectorXd u;                        // joint torques applied over the step [N m]
  long revolutions0 = 0, revolutions1 = 0;  // net section crossings before and after
  long sections = 0;                        // crossings located up to t1
  bool crossed = false;                     // the step crossed the section
  double t_cross = 0;          // where (the step ends there only if a pulse starts there) [s]
  bool active = false;         // the law acted at the last crossing (or acts on this step)
  Eigen::VectorXd last_pulse;  // the last non-zero input held from a crossing (empty: none) [N m]
  double last_pulse_t = 0;     // its start [s]
};

struct RunResult {
  RunStatus status = RunStatus::ok;
  std::string message;  // why it ended early
  double t_end = 0;
  long sections = 0;
  long revolutions = 0;
  bool converged = false;       // step_norm below converge_tol at the last crossing, or the
                                // law's own criterion (set by its report)
  Eigen::VectorXd fixed_point;  // last section state (q, qd); empty before any crossing
  Eigen::VectorXd final_state;  // (q, qd) at the end of the run
  double step_norm = std::numeric_limits<double>::quiet_NaN();
  double t_converged = -1;  // first crossing of the final run of step_norm < tol, or the time
                            // from which the law's own criterion held (-1: none)
  double max_abs_u = 0;     // largest applied joint torque [N m]
  double max_abs_u_commanded = 0;  // largest torque the law commanded [N m]
  long steps = 0;                  // steps taken
  long saturated_steps = 0;        // steps on which an actuator limit bound (applied != commanded)
  long split_steps = 0;            // steps ended at a crossing, where a law's pulse started
  std::vector<std::string> notes;  // what the user should know about the model (contacts, ...)
  nlohmann::json constraints;  // what the model's limits and contacts did (sim/constraint_ledger.h)
                               // for a model that has them; empty otherwise
  double energy_start = 0, energy_end = 0;  // [J]
  double wall_seconds = 0;
  bool singular = false;  // the law met a singular point, whether or not it stopped there
  std::string controller_name = "none";  // the name of what closed the loop
  nlohmann::json controller;             // the law's own summary keys (set by its observer)
};

// What the loop feeds; every callback is optional. Observers watch: they do not change the
// simulation. A law's report completes the result in end() (its own convergence criterion,
// its summary keys).
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // before the first sample: the names of the section law's extra columns
  virtual void begin(const std::vector<std::string>& section_log_names) { (void)section_log_names; }
  // a trajectory sample: time, state (section joint as simulated, see revolutions), the joint
  // torques applied and those the law commanded (they differ where an actuator limit binds)
  virtual void sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                      const Eigen::VectorXd& u, const Eigen::VectorXd& u_commanded,
                      long revolutions) {
    (void)t, (void)qpos, (void)qvel, (void)u, (void)u_commanded, (void)revolutions;
  }
  // a step law's answer at the start of a step (also the answer that stops the run)
  virtual void law_output(const StepState& state, const StepCommand& command) {
    (void)state, (void)command;
  }
  // every step, right after it is taken and before the events at its end (a hold ending, a
  // crossing's law update) are handled
  virtual void step(const MotionStep& step) { (void)step; }
  // each located crossing, with what the section law committed there
  virtual void section(const SectionRecord& record) { (void)record; }
  // the end of the run: an observer that reports on the law completes the result here
  virtual void end(RunResult& result) { (void)result; }
};

using Observers = std::vector<RunObserver*>;

// A run ends at `duration`, or earlier: when the state diverges, when a step law asks to stop,
// when stop_when_converged and step_norm has stayed below converge_tol on converge_sections
// crossings in a row (status ok), or when step_norm has stayed at or above escape_norm on
// escape_sections crossings in a row (status escaped). The first crossing has no step_norm and
// counts toward neither.
// The first three are the parameters run.* (their meaning is in the table of
// scenario/parameter_table.cc, docs/parameters.md).
struct ClosedLoopSettings {
  double duration = 10;        // [s]
  double log_dt = 0.005;       // [s]
  double converge_tol = 1e-6;  // on step_norm
  bool stop_when_converged = false;
  int converge_sections = 1;  // crossings in a row below converge_tol
  double escape_norm = std::numeric_limits<double>::infinity();  // inf: never
  int escape_sections = 1;  // crossings in a row at or above escape_norm
};

// A closed-loop run apart from its law: the plant, its section, the start, the settings.
struct RunSpec {
  const mjModel* model = nullptr;
  Section section;
  Eigen::VectorXd qpos0, qvel0;  // the state at t = 0
  ClosedLoopSettings settings;
  Interrupt interrupt;  // polled before every step (base/progress.h); empty: never
};

// Runs `law` (used for this run only: its state moves on) from spec's start to its duration.
RunResult run_closed_loop(const RunSpec& spec, ControlLaw law, const Observers& observers = {},
                          const Progress& progress = {});

}  // namespace gymsim
