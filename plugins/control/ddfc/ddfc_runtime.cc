#include "plugins/control/ddfc/ddfc_runtime.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gymsim {
namespace {

std::optional<DdfcFastStage> fast_stage(const DdfcDesign& d) {
  if (!d.fast) return std::nullopt;
  return DdfcFastStage{d.fast->compensator, d.fast->projection, d.settings.fast_below,
                       d.settings.fast_leave};
}

}  // namespace

DdfcSectionLaw::DdfcSectionLaw(const DdfcDesign& design, FastRedesign redesign,
                               LawRedesign handover)
    : law_(design.compensator, design.projection, design.settings.epsilon, design.settings.u_max,
           fast_stage(design)),
      redesign_(design.fast ? std::move(redesign) : FastRedesign{}),
      below_(design.settings.fast_below),
      leave_(design.settings.fast_leave),
      designed_qd1_(design.fast ? design.fast->orbit_qd1 : 0),
      coords_(design.lin.coords),
      tau_(design.settings.tau),
      log_size_(design.projection.rows() + 1 + (design.fast ? 1 : 0)),
      lower_(design.u_lower),
      upper_(design.u_upper),
      state_(law_.initial_state()) {
  if (!design.capture) return;
  // the capture stage within the law's limit, where there is one, and the actuators' ranges
  Eigen::VectorXd lower = lower_, upper = upper_;
  if (design.settings.u_max > 0) {
    lower = lower.cwiseMax(-design.settings.u_max);
    upper = upper.cwiseMin(design.settings.u_max);
  }
  capture_ = std::make_unique<DdfcCaptureLaw>(design.capture, lower, upper);
  capture_below_ = design.settings.capture_below;
  capture_near_ = design.settings.capture_near;
  capturing_ = true;  // from the start, until the motion repeats near the orbit
  if (design.settings.design != DdfcDesignKind::paper) handover_ = std::move(handover);
  law_qd1_ = design.orbit.x0[design.orbit.x0.size() / 2];
}

void DdfcSectionLaw::redesign_law(const Eigen::VectorXd& full) {
  const double qd1 = full[full.size() / 2];
  if (!handover_ || std::abs(qd1 - law_qd1_) <= kRedesignStep) return;
  try {
    const DdfcDesign d = handover_(full);
    law_ = DdfcLaw(d.compensator, d.projection, law_.epsilon(), law_.u_max(), fast_stage(d));
    law_qd1_ = qd1;
    if (d.fast) designed_qd1_ = d.fast->orbit_qd1;
    handover_redesigned_at_.push_back(qd1);
  } catch (const std::exception& e) {
    failures_.push_back(fmt::format("handover at qd1 = {:.4f}: {}", qd1, e.what()));
  }
}

StepLaw* DdfcSectionLaw::between_crossings() { return capturing_ ? capture_.get() : nullptr; }

bool DdfcSectionLaw::capture_from(const Crossing& x, const Eigen::VectorXd& full,
                                  const Eigen::VectorXd& z) {
  if (!capture_) return false;
  const double difference = state_.previous.size() ? (z - state_.previous).norm()
                                                   : std::numeric_limits<double>::infinity();
  if (capturing_) {
    // the motion repeats near the design orbit: the delayed-feedback law takes over
    if (difference < capture_below_ &&
        capture_->design().distance(x.qpos, x.qvel) < capture_near_) {
      capturing_ = false;
      handovers_.push_back(x.t);
      redesign_law(full);
    }
  } else if (!(difference < law_.epsilon())) {
    capturing_ = true;  // the law has let go
  }
  return capturing_;
}

std::vector<std::string> DdfcSectionLaw::log_names() const {
  std::vector<std::string> names;
  const Eigen::Index ys = log_size_ - 1 - (law_.scheduled() ? 1 : 0);
  for (Eigen::Index i = 0; i < ys; ++i) names.push_back(fmt::format("y{}", i + 1));
  names.push_back("difference");
  if (law_.scheduled()) names.push_back("stage");  // 0 capture, 1 fast (NaN while off)
  return names;
}

void DdfcSectionLaw::redesign_fast_stage(const Eigen::VectorXd& full, const Eigen::VectorXd& z) {
  if (!redesign_ || state_.stage != 0 || state_.previous.size() == 0) return;
  if (!((z - state_.previous).norm() < below_)) return;  // the fast stage is not taking over
  const double qd1 = full[full.size() / 2];
  if (std::abs(qd1 - designed_qd1_) <= kRedesignStep) return;
  designed_qd1_ = qd1;  // a failure is not tried again at the same qd1 either
  try {
    const DdfcDesign::Fast f = redesign_(full);
    law_ = DdfcLaw(law_.controller(), law_.projection(), law_.epsilon(), law_.u_max(),
                   DdfcFastStage{f.compensator, f.projection, below_, leave_});
    redesigned_at_.push_back(qd1);
  } catch (const std::exception& e) {
    failures_.push_back(fmt::format("at qd1 = {:.4f}: {}", qd1, e.what()));
  }
}

Pulse DdfcSectionLaw::at_section(long, const Crossing& x) {
  Eigen::VectorXd full(x.qpos.size() + x.qvel.size());
  full << x.qpos, x.qvel;
  const Eigen::VectorXd z = coords_.to_z(full);
  if (capture_from(x, full, z)) {
    // the capture stage acts until the next crossing; the law's own state as when it is off
    ++capture_crossings_;
    state_.previous = z;
    state_.xhat.setZero();
    state_.stage = 0;
    Pulse p;
    p.u = Eigen::VectorXd::Zero(lower_.size());
    p.duration = 0;
    p.log = Eigen::VectorXd::Constant(log_size_, std::numeric_limits<double>::quiet_NaN());
    return p;
  }
  redesign_fast_stage(full, z);
  const DdfcLawOutput out = law_.step(z, state_);
  Pulse p;
  p.u = out.u;
  p.duration = tau_;
  p.active = out.active;
  // the actuators' ranges bind too (the loop clips the pulse to them)
  p.saturated = out.saturated || (out.u.array() < lower_.array()).any() ||
                (out.u.array() > upper_.array()).any();
  p.log = Eigen::VectorXd::Constant(log_size_, std::numeric_limits<double>::quiet_NaN());
  if (out.y.size()) {
    p.log.head(out.y.size()) = out.y;
    p.log[out.y.size()] = out.difference;
    if (law_.scheduled() && out.active) p.log[out.y.size() + 1] = out.stage;
  }
  return p;
}

void DdfcSummary::section(const SectionRecord& r) {
  if (r.active) {
    if (!(first_active_ >= 0)) first_active_ = r.t;
    ++active_;
  }
  saturated_ += r.saturated ? 1 : 0;
}

void DdfcSummary::end(RunResult& result) {
  result.controller = design_;
  result.controller["first_active_time"] =
      first_active_ >= 0 ? nlohmann::json(first_active_) : nlohmann::json(nullptr);
  result.controller["active_sections"] = active_;
  result.controller["saturated_sections"] = saturated_;
  if (law_ && law_->scheduled()) {
    result.controller["fast_redesigned_at_qd1"] = law_->redesigned_at();
    result.controller["fast_redesign_failures"] = law_->redesign_failures();
  }
  if (law_ && law_->has_capture()) {
    result.controller["capture_crossings"] = law_->capture_crossings();
    result.controller["capture_handovers"] = law_->handovers();
    result.controller["capturing_at_end"] = law_->capturing();
    result.controller["handover_redesigned_at_qd1"] = law_->handover_redesigned_at();
    if (!law_->scheduled()) result.controller["redesign_failures"] = law_->redesign_failures();
  }
}

}  // namespace gymsim
