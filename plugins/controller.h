// The plugin side of a control law in a run: what the event loop asks of it.
//
// At each located section crossing (between steps, never inside an RK4 stage)
// the loop hands the controller the crossing; the controller commits its
// discrete update and answers with the input to hold and for how long. The
// loop ends a hold exactly at its end time (a fractional step) and then holds zero.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plugins/scenario.h"
#include "plugins/simulator.h"

namespace gymsim {

struct Hold {
  Eigen::VectorXd u;                                       // actuator inputs (nu) [N m]
  double until = std::numeric_limits<double>::infinity();  // end of the hold [s]
  bool active = false;                                     // the law acted at this crossing
  Eigen::VectorXd log;  // the controller's own sections.csv columns (log_names())
};

// What a law sampled once per step sees: the state at the start of the step and MuJoCo's
// position and velocity stages computed there (Simulator::begin_step), which the step then
// goes on from, so the law's mass matrix, bias forces, ... cost no MuJoCo pass of their own.
// Only those stages are current in `stages` (not qacc, actuator forces or ctrl).
struct StepState {
  double t;
  Eigen::Map<const Eigen::VectorXd> qpos, qvel;
  const mjData& stages;
};

class Controller {
 public:
  virtual ~Controller() = default;
  virtual std::string name() const = 0;
  virtual Hold on_section(long k, const Crossing& x) = 0;

  // Laws that act continuously (composite control) are sampled once per step:
  // the loop calls on_step with the state at the start of each step and holds
  // the input it returns over that step (zero-order hold at the model's timestep).
  virtual bool samples_every_step() const { return false; }
  virtual Eigen::VectorXd on_step(const StepState& state) {
    (void)state;
    return {};
  }
  // Set when the law asks the loop to stop (a singular point, say): the reason.
  virtual std::string stop_reason() const { return {}; }
  // The law's own success criterion at the final state, if it has one (else the
  // loop's: step_norm below run.converge_tol at the last crossing).
  virtual std::optional<bool> converged(const Eigen::VectorXd& qpos,
                                        const Eigen::VectorXd& qvel) const {
    (void)qpos, (void)qvel;
    return std::nullopt;
  }
  // With an own criterion: the time from which it has held up to the end of the run
  // (the run's time_to_converge); NaN while it does not hold.
  virtual double converged_since() const { return std::numeric_limits<double>::quiet_NaN(); }

  // names of the extra sections.csv columns each Hold fills (y1.., say)
  virtual std::vector<std::string> log_names() const { return {}; }
  // extra summary keys (design, spectrum, ...)
  virtual nlohmann::json summary() const { return nlohmann::json::object(); }
};

// One sample of a per-step law at the simulator's state, held over the next step (the run
// loop calls this before each step of a controller with samples_every_step()).
struct StepSample {
  Eigen::VectorXd u;    // the input held over the step [N m]
  std::string status;   // empty: take the step; "stopped" (the law asked) or "diverged"
  std::string message;  // why not
};
StepSample sample_step_law(Controller& controller, Simulator& sim);

// The controller named by the scenario's `controller` parameter.
std::unique_ptr<Controller> make_controller(const Scenario& scenario);

}  // namespace gymsim
