// Composite control in a run (paper 2, §4–5): the law of controllers/composite_law.h fed with
// the coordinates of composite_coordinates.h, sampled at every step (zero-order hold at the
// model's timestep, 1 kHz for the shipped models), and the observer that writes its summary.
//
// The law answers each step with the joint torques it wants (clipped to its u_max; the loop
// clips them to the actuators' ranges and logs both), flags a step where an actuator's range
// binds, or asks the loop to stop at a singular point (on_singular = stop); what it saw there
// is its last() sample. A run that ends early (a singular point, a divergence) after a limit
// bound says the actuators are too weak. CompositeSummary, fed by the loop at every sample,
// turns those into the summary keys: the gains, the targets (each with its settle times for
// 1e-2 and 1e-6: the first sample after which |q − q*|∞ and |q̇|∞ stayed below), predicted and
// linearised poles, max_abs_u (and per joint), min_h_ratio, singular (and singular_time,
// singular_state, singular_h_ratio), singular_steps, saturated_steps. The law's own criterion,
// which CompositeSummary writes into the run's result: |q − q*|∞ < 1e-2 and |q̇|∞ < 1e-2 at the
// end (every joint modulo 2π), q* the target active then.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "plugins/control/composite/composite_coordinates.h"
#include "plugins/control/composite/composite_design.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/control_law.h"
#include "plugins/sim/settle_clock.h"

namespace gymsim {

// What the law saw at a sample.
struct CompositeSample {
  size_t stage = 0;        // index of the active target
  double error = 0;        // max(|q − q*|∞ (centre joint unwrapped), |q̇|∞) [rad, rad/s]
  double h_ratio = 0;      // |h_c| / h_scale
  bool singular = false;   // a singular point
  bool saturated = false;  // a torque was clipped to ±u_max or is beyond an actuator's range
};

// A change of the centre joint on the way (CompositeStepLaw): where |h_c| of the one in use
// fell toward the singular tolerance and another's was larger.
struct CenterSwitch {
  double t = 0;  // [s]
  int from = 0, to = 0;
  double h_ratio_from = 0, h_ratio_to = 0;
};

class CompositeStepLaw final : public StepLaw {
 public:
  // Copies the model; designs (design_composite) with its own coordinates, one design per
  // centre joint of `centers` (empty: settings.law.center alone), the first in use at the start.
  // With more than one, the law changes to another centre at a step where |h_c| / h_scale of
  // the one in use is below kSwitchRatio times the singular tolerance and another's is at least
  // twice as large there.
  CompositeStepLaw(const mjModel* m, const CompositeSettings& settings,
                   const std::vector<int>& centers = {});
  static constexpr double kSwitchRatio = 5;

  void at_step(const StepState& state, StepCommand& out) override;
  const CompositeDesign& design() const { return designs_.front(); }  // the first centre's
  const CompositeDesign& active() const { return designs_[active_]; }
  const CompositeSample& last() const { return last_; }  // of the last at_step
  const std::vector<CenterSwitch>& switches() const { return switches_; }

 private:
  // the centre with the largest |h_c| at this state, if it is worth a change
  void maybe_switch(const StepState& state, double h_ratio);

  CompositeCoordinates coords_;
  std::vector<CompositeDesign> designs_;
  size_t active_ = 0;
  Eigen::VectorXd lower_, upper_;  // the actuators' joint torque ranges [N m]
  CompositeSample last_;
  std::vector<CenterSwitch> switches_;
};

class CompositeSummary final : public RunObserver {
 public:
  // reads law.last() at each of the law's outputs; the law must outlive this
  CompositeSummary(const CompositeStepLaw& law, const ChainInfo& chain);
  void law_output(const StepState& state, const StepCommand& command) override;
  void end(RunResult& result) override;
  // a key of the summary the design gave (the centre joint's trials, say)
  void add(const std::string& key, nlohmann::json value) { added_[key] = std::move(value); }

 private:
  struct Stage {
    bool started = false;
    double from = 0, max_u = 0;  // [s], [N m]
    SettleClock coarse, fine;
  };
  nlohmann::json summary() const;

  const CompositeStepLaw& law_;
  const CompositeDesign& design_;
  const ChainInfo& chain_;
  std::vector<Stage> stages_;
  Eigen::VectorXd max_u_joint_;  // [N m] (n − 1)
  double last_t_ = 0;
  double min_h_ratio_ = std::numeric_limits<double>::infinity();
  bool singular_ = false, stopped_ = false;
  double singular_time_ = 0, singular_ratio_ = 0;
  Eigen::VectorXd singular_state_;
  long singular_steps_ = 0, saturated_steps_ = 0;
  double max_commanded_ = 0;  // [N m]
  nlohmann::json added_ = nlohmann::json::object();
};

}  // namespace gymsim
