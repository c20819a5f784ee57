// `gymsim run`: simulate a scenario headless with its controller, streaming
// trajectory samples and section records to a sink.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "plugins/controller.h"
#include "plugins/scenario.h"

namespace gymsim {

// One Poincaré crossing, as sections.csv records it.
struct SectionRecord {
  long k = 0;                  // crossing number, 1 for the first
  double t = 0;                // located crossing time [s]
  Eigen::VectorXd qpos, qvel;  // located state (section joint reduced to the level)
  Eigen::VectorXd u;           // input held from this crossing on [N m]
  double step_norm = 0;        // |x(k) - x(k-1)| over (q, qd); NaN for k = 1
  bool active = false;         // the control law acted
  Eigen::VectorXd log;         // the controller's extra columns (Controller::log_names())
};

// One step of the loop, for sinks that watch every step (the pictures: plugins/recorder.h).
struct MotionStep {
  double t0 = 0, t1 = 0;                    // start and end of the step [s]
  Eigen::VectorXd qpos0, qvel0;             // state at t0 (section joint as simulated)
  Eigen::VectorXd qpos1, qvel1;             // state at t1 (after a crossing: reduced to the level)
  Eigen::VectorXd u;                        // input held over the step [N m]
  long revolutions0 = 0, revolutions1 = 0;  // net section crossings before and after
  long sections = 0;                        // crossings located up to t1
  bool crossed = false;                     // the step ends on a section crossing
  bool active = false;        // the law acted at the last crossing (or acts on this step)
  Eigen::VectorXd last_hold;  // the last non-zero hold (empty: none yet) [N m]
  double last_hold_t = 0;     // its start [s]
};

class RunSink {
 public:
  virtual ~RunSink() = default;
  // before the first sample: the names of the controller's extra section columns
  virtual void begin(const std::vector<std::string>& section_log_names) { (void)section_log_names; }
  // a trajectory sample: time, state (section joint as simulated, see revolutions), input
  virtual void sample(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel,
                      const Eigen::VectorXd& u, long revolutions) = 0;
  virtual void section(const SectionRecord& record) = 0;
  // Every step, right after it is taken and before the events at its end (a hold ending, a
  // crossing's controller update) are handled; called only if wants_steps() (filling the
  // record copies the state twice per step).
  virtual bool wants_steps() const { return false; }
  virtual void step(const MotionStep& step) { (void)step; }
};

struct RunResult {
  std::string status = "ok";  // "ok", "diverged" or "stopped" (the law asked; see message)
  std::string message;        // why it stopped early
  double t_end = 0;
  long sections = 0;
  long revolutions = 0;
  bool converged = false;       // step_norm below run.converge_tol at the last crossing
  Eigen::VectorXd fixed_point;  // last section state (q, qd); empty before any crossing
  Eigen::VectorXd final_state;  // (q, qd) at the end of the run
  double step_norm = std::numeric_limits<double>::quiet_NaN();
  double t_converged = -1;  // first crossing of the final run of step_norm < tol, or the
                            // controller's converged_since() (-1: none)
  double max_abs_u = 0;     // [N m]
  double energy_start = 0, energy_end = 0;  // [J]
  double wall_seconds = 0;
  nlohmann::json controller;  // the controller's own summary keys
};

// progress(t, duration, sections) is called every couple of wall-clock seconds.
using Progress = std::function<void(double t, double duration, long sections)>;

RunResult run_scenario(const Scenario& scenario, RunSink& sink, const Progress& progress = {});
// The same with a controller made beforehand (make_controller(scenario)).
RunResult run_scenario(const Scenario& scenario, Controller& controller, RunSink& sink,
                       const Progress& progress = {});

struct ClosedLoopSettings {
  double duration = 10;              // simulated time [s]
  double log_dt = 0.005;             // trajectory sample interval (0: every step) [s]
  double converge_tol = 1e-6;        // step_norm below which the run counts as converged
  bool stop_when_converged = false;  // end at the first crossing below converge_tol

  static ClosedLoopSettings from(const Scenario& scenario);  // run.duration, log_dt, converge_tol
};

// The loop behind run_scenario, for any controller and start (design checks, sweeps).
RunResult run_closed_loop(const mjModel* model, const Section& section,
                          const Eigen::VectorXd& qpos0, const Eigen::VectorXd& qvel0,
                          Controller& controller, const ClosedLoopSettings& settings, RunSink& sink,
                          const Progress& progress = {});

// A sink that keeps nothing.
class NullSink final : public RunSink {
 public:
  void sample(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
              long) override {}
  void section(const SectionRecord&) override {}
};

// The summary.json object the contract names (scenario, controller, duration, ...).
nlohmann::json summary_json(const Scenario& scenario, const RunResult& result);

}  // namespace gymsim
