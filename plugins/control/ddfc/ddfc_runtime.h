// DDFC in a run (paper 1, eq. 23-24): the runtime law bound to the closed loop, and the
// observer that writes its summary.
//
// At each located crossing the law takes the section state x(k), forms y = mu P (x(k) -
// x(k-1)) in the design's coordinates and, while |x(k) - x(k-1)| < epsilon, commits the
// compensator's update and a pulse u(k) held for tau (controllers/ddfc_law.h). Its state (x̂,
// x(k-1)) is DdfcLawState, readable at any time. DdfcSummary counts what the law did and gives
// the design's summary keys.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controllers/ddfc_law.h"
#include "plugins/analysis/linearize.h"
#include "plugins/control/ddfc/ddfc_capture.h"
#include "plugins/control/ddfc/ddfc_design.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/control_law.h"

namespace gymsim {

// The gain schedule's fast stage designed at the section state x = (qpos, qvel) (fast_stage_at
// bound to the model designed on); throws when it cannot be.
using FastRedesign = std::function<DdfcDesign::Fast(const Eigen::VectorXd& x)>;
// The whole law designed at the section state x (design_at bound to the model designed on).
using LawRedesign = std::function<DdfcDesign(const Eigen::VectorXd& x)>;

class DdfcSectionLaw final : public SectionLaw {
 public:
  // redesign (optional, for a scheduled design): called when the fast stage is about to take
  // over at a qd1 more than kRedesignStep from the one its gains were designed at
  // handover (optional, for a design with a capture stage): called at a handover at a qd1 more
  // than kRedesignStep from the one the law was designed at. The capture stage brings the motion
  // near the family of orbits, not always to the design orbit's qd1 (moving along the family
  // needs energy, which torques at nearly straight joints add slowly), and the delayed-feedback
  // law holds a family member only with the gains of one nearby.
  explicit DdfcSectionLaw(const DdfcDesign& design, FastRedesign redesign = {},
                          LawRedesign handover = {});
  static constexpr double kRedesignStep = 0.02;  // [rad/s]

  // y1..yd (the law's y(k)) and difference (|x(k) - x(k-1)|); NaN at the first crossing
  std::vector<std::string> log_names() const override;
  Pulse at_section(long k, const Crossing& x) override;
  // the capture stage while it acts (the design has one and the delayed-feedback law does not
  // hold the motion), else none
  StepLaw* between_crossings() override;

  const DdfcLawState& state() const { return state_; }
  bool scheduled() const { return law_.scheduled(); }
  // the qd1 of each orbit the fast stage was designed again at, and the failed attempts
  const std::vector<double>& redesigned_at() const { return redesigned_at_; }
  const std::vector<std::string>& redesign_failures() const { return failures_; }
  // the capture stage: whether the design has one, whether it acts now, the crossings it acted
  // over and the times it handed over to the delayed-feedback law [s]
  bool has_capture() const { return capture_ != nullptr; }
  bool capturing() const { return capturing_; }
  long capture_crossings() const { return capture_crossings_; }
  const std::vector<double>& handovers() const { return handovers_; }
  // the qd1 of each handover the law was designed again at
  const std::vector<double>& handover_redesigned_at() const { return handover_redesigned_at_; }

 private:
  void redesign_fast_stage(const Eigen::VectorXd& full, const Eigen::VectorXd& z);
  // at a crossing: whether the capture stage acts from here to the next one
  bool capture_from(const Crossing& x, const Eigen::VectorXd& full, const Eigen::VectorXd& z);
  void redesign_law(const Eigen::VectorXd& full);

  DdfcLaw law_;
  FastRedesign redesign_;
  double below_ = 0, leave_ = 0, designed_qd1_ = 0;
  std::vector<double> redesigned_at_;
  std::vector<std::string> failures_;
  SectionCoordinates coords_;
  double tau_;
  Eigen::Index log_size_;          // design coordinates + 1 (+ 1 for the stage of a schedule)
  Eigen::VectorXd lower_, upper_;  // the actuators' joint torque ranges [N m]
  DdfcLawState state_;
  std::unique_ptr<DdfcCaptureLaw> capture_;  // none without a capture stage
  double capture_below_ = 0, capture_near_ = 0;
  bool capturing_ = false;
  long capture_crossings_ = 0;
  std::vector<double> handovers_;
  LawRedesign handover_;
  double law_qd1_ = 0;  // the qd1 of the orbit the delayed-feedback law's gains were designed at
  std::vector<double> handover_redesigned_at_;
};

// Keeps what the law did in a run and writes the summary keys into its result: the design
// (DdfcDesign::to_json), first_active_time, active_sections, saturated_sections (and the fast
// stage's redesigns).
class DdfcSummary final : public RunObserver {
 public:
  explicit DdfcSummary(nlohmann::json design, const DdfcSectionLaw* law = nullptr)
      : design_(std::move(design)), law_(law) {}
  void section(const SectionRecord& record) override;
  void end(RunResult& result) override;

 private:
  nlohmann::json design_;
  const DdfcSectionLaw* law_;  // for the redesigns it made (owned by the same Controller)
  double first_active_ = -1;   // [s]
  long active_ = 0, saturated_ = 0;
};

}  // namespace gymsim
