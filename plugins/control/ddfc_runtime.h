// DDFC in a run (paper 1, eq. 23-24): the runtime law bound to the closed loop, and its report.
//
// At each located crossing the law takes the section state x(k), forms y = mu P (x(k) -
// x(k-1)) in the design's coordinates and, while |x(k) - x(k-1)| < epsilon, commits the
// compensator's update and a pulse u(k) held for tau (controllers/ddfc_law.h). Its state (x̂,
// x(k-1)) is DdfcLawState, readable at any time. The report counts what the law did and gives
// the design's summary keys.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/ddfc_law.h"
#include "plugins/analysis/linearize.h"
#include "plugins/control/controller.h"
#include "plugins/control/ddfc_design.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/control_law.h"

namespace gymsim {

class DdfcSectionLaw final : public SectionLaw {
 public:
  explicit DdfcSectionLaw(const DdfcDesign& design);

  // y1..yd (the law's y(k)) and difference (|x(k) - x(k-1)|); NaN at the first crossing
  std::vector<std::string> log_names() const override;
  Pulse at_section(long k, const Crossing& x) override;

  const DdfcLawState& state() const { return state_; }

 private:
  DdfcLaw law_;
  SectionCoordinates coords_;
  double tau_;
  Eigen::Index log_size_;          // design coordinates + 1
  Eigen::VectorXd lower_, upper_;  // the actuators' joint torque ranges [N m]
  DdfcLawState state_;
};

// The summary keys: the design (DdfcDesign::to_json), first_active_time, active_sections,
// saturated_sections.
class DdfcReport final : public RunObserver {
 public:
  explicit DdfcReport(nlohmann::json design) : design_(std::move(design)) {}
  void section(const SectionRecord& record) override;
  void end(RunResult& result) override;

 private:
  nlohmann::json design_;
  double first_active_ = -1;  // [s]
  long active_ = 0, saturated_ = 0;
};

// The runtime law and its report; refuses (throws) a design whose A_c is not Schur unless
// design.settings.force.
Controller make_ddfc_controller(const DdfcDesign& design);

}  // namespace gymsim
