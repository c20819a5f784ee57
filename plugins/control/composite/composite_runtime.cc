#include "plugins/control/composite/composite_runtime.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "plugins/base/json_output.h"

namespace gymsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kConvergeTol = 1e-2;  // |q - q*|, |qd| below this at the end: converged
constexpr double kFineTol = 1e-6;      // the finer settle time reported beside it

}  // namespace

CompositeStepLaw::CompositeStepLaw(const mjModel* m, const CompositeSettings& settings,
                                   const std::vector<int>& centers)
    : coords_(m), lower_(coords_.chain().u_lower), upper_(coords_.chain().u_upper) {
  check_input_limit(coords_.chain(), settings.law.u_max, "u_max");
  for (const int c : centers.empty() ? std::vector<int>{settings.law.center} : centers) {
    CompositeSettings s = settings;
    s.law.center = c;
    designs_.push_back(design_composite(m, coords_, s));
  }
}

void CompositeStepLaw::maybe_switch(const StepState& state, double h_ratio) {
  if (designs_.size() < 2) return;
  const CompositeDesign& now = designs_[active_];
  if (!(h_ratio < kSwitchRatio * now.settings.law.singular_tol)) return;
  const size_t stage = now.stage_at(state.t);
  size_t best = active_;
  double best_ratio = h_ratio;
  for (size_t i = 0; i < designs_.size(); ++i) {
    if (i == active_) continue;
    const CompositeParams& law = designs_[i].settings.law;
    const CompositeInputs in =
        composite_inputs(coords_, law.center, designs_[i].stages[stage].target, state.qpos,
                         state.qvel, nullptr, &state.data);
    const double r = composite_step(law, in).h_ratio;
    if (r > best_ratio) best = i, best_ratio = r;
  }
  if (best == active_ || !(best_ratio >= 2 * h_ratio)) return;
  switches_.push_back(
      {state.t, now.settings.law.center, designs_[best].settings.law.center, h_ratio, best_ratio});
  active_ = best;
}

void CompositeStepLaw::at_step(const StepState& state, StepCommand& out) {
  const Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
  CompositeInputs in;
  CompositeOutput o;
  for (int pass = 0; pass < 2; ++pass) {
    const CompositeDesign& d = designs_[active_];
    const size_t stage = d.stage_at(state.t);
    in = composite_inputs(coords_, d.settings.law.center, d.stages[stage].target, qpos, qvel,
                          nullptr, &state.data);
    o = composite_step(d.settings.law, in);
    const size_t was = active_;
    if (pass == 0) maybe_switch(state, o.h_ratio);
    if (active_ == was) break;  // no change: this answer stands
  }
  const CompositeParams& law = designs_[active_].settings.law;
  const size_t stage = designs_[active_].stage_at(state.t);
  out.u.setZero(coords_.n() - 1);
  out.stop.clear();
  const bool limited =
      (o.tau.array() < lower_.array()).any() || (o.tau.array() > upper_.array()).any();
  last_ = {stage, kNaN, o.h_ratio, o.singular, o.saturated || limited};
  if (o.singular && law.on_singular == CompositeParams::OnSingular::stop) {
    out.stop = fmt::format(
        "composite: singular point at t = {:.6g} s: |h_c|/h_scale = {:.3g} < singular_tol = "
        "{:.3g} (the centre joint cannot move sigma'''), q = ({})",
        state.t, o.h_ratio, law.singular_tol, fmt::join(qpos, ", "));
    return;
  }
  out.u = o.tau;
  last_.error = std::max(in.q_err.cwiseAbs().maxCoeff(), qvel.cwiseAbs().maxCoeff());
}

CompositeSummary::CompositeSummary(const CompositeStepLaw& law, const ChainInfo& chain)
    : law_(law),
      design_(law.design()),
      chain_(chain),
      stages_(design_.stages.size(), Stage{false, 0, 0, {kConvergeTol}, {kFineTol}}),
      max_u_joint_(Eigen::VectorXd::Zero(chain.n - 1)) {}

void CompositeSummary::law_output(const StepState& state, const StepCommand& command) {
  const CompositeSample& sample = law_.last();
  const double t = state.t;
  last_t_ = t;
  Stage& stage = stages_[sample.stage];
  if (!stage.started) {
    stage.started = true;
    stage.from = t;
  }
  min_h_ratio_ = std::min(min_h_ratio_, sample.h_ratio);
  if (sample.singular) {
    ++singular_steps_;
    if (!singular_) {
      singular_ = true;
      singular_time_ = t;
      singular_state_.resize(2 * state.qpos.size());
      singular_state_ << state.qpos, state.qvel;
      singular_ratio_ = sample.h_ratio;
    }
    if (!command.stop.empty()) {
      stopped_ = true;
      return;
    }
  }
  saturated_steps_ += sample.saturated ? 1 : 0;
  max_commanded_ = std::max(max_commanded_, command.u.cwiseAbs().maxCoeff());
  // what the actuators apply: the command clipped to their ranges
  const Eigen::VectorXd tau = command.u.cwiseMax(chain_.u_lower).cwiseMin(chain_.u_upper);
  max_u_joint_ = max_u_joint_.cwiseMax(tau.cwiseAbs());
  stage.max_u = std::max(stage.max_u, tau.cwiseAbs().maxCoeff());
  stage.coarse.sample(t, sample.error);
  stage.fine.sample(t, sample.error);
}

void CompositeSummary::end(RunResult& r) {
  r.controller = summary();
  r.singular = singular_;
  // the law's own criterion at the final state, every joint modulo 2 pi
  const size_t now = design_.stage_at(last_t_);
  const Eigen::Index n = r.final_state.size() / 2;
  const Eigen::VectorXd q = r.final_state.head(n), qd = r.final_state.tail(n);
  const double err = std::max(angle_error(q, design_.stages[now].target.q).cwiseAbs().maxCoeff(),
                              qd.cwiseAbs().maxCoeff());
  r.converged = r.status == RunStatus::ok && !stopped_ && err < kConvergeTol;
  if ((stopped_ || r.status != RunStatus::ok) && saturated_steps_ > 0 && chain_.u_limited) {
    // the run ended early after the motors could not give what the law asked for
    const double limit = std::min(chain_.u_upper.minCoeff(), -chain_.u_lower.maxCoeff());
    r.message = fmt::format(
        "composite: the actuators are too weak for this start: the commanded torque exceeded "
        "their range on {} steps (largest {:.4g} N m, range +-{:.4g} N m){}{}",
        saturated_steps_, max_commanded_, limit, r.message.empty() ? "" : "; then ", r.message);
    r.controller["failure"] = "actuator_limit";
  }
  const double since = stages_[now].coarse.since;  // |q - q*|, |qd| < 1e-2 from then on
  r.t_converged = r.converged && std::isfinite(since) ? since : -1;
}

nlohmann::json CompositeSummary::summary() const {
  const CompositeParams& law = design_.settings.law;
  nlohmann::json j;
  j["law"] = "composite control, paper 2 eq. (33), Theorem 2";
  nlohmann::json switches = nlohmann::json::array();
  for (const CenterSwitch& c : law_.switches()) {
    switches.push_back({{"t", c.t},
                        {"from", c.from},
                        {"to", c.to},
                        {"h_ratio_from", c.h_ratio_from},
                        {"h_ratio_to", c.h_ratio_to}});
  }
  if (!switches.empty()) j["center_switches"] = switches;
  j["theta"] = law.theta;
  j["k"] = vector_json(law.k);
  j["center_joint"] = law.center;
  j["k_slow"] = vector_json(law.k_slow);
  j["u_max"] = law.u_max;
  j["singular_tol"] = law.singular_tol;
  j["on_singular"] = to_string(law.on_singular);
  j["hold"] = design_.settings.hold;
  j["converge_tol"] = kConvergeTol;
  nlohmann::json targets = nlohmann::json::array();
  for (size_t i = 0; i < stages_.size(); ++i) {
    const CompositeStage& design = design_.stages[i];
    const Stage& s = stages_[i];
    targets.push_back({{"q", vector_json(design.target.q)},
                       {"p", design.target.p},
                       {"from", s.started ? nlohmann::json(s.from) : nlohmann::json()},
                       {"settle_time_1e-2", number_or_null(s.coarse.since)},
                       {"settle_time_1e-6", number_or_null(s.fine.since)},
                       {"max_abs_u", s.max_u},
                       {"predicted_poles", spectrum_json(design.predicted)},
                       {"linearized_poles", spectrum_json(design.linearized)},
                       {"sampled_poles", spectrum_json(design.sampled)}});
    if (design.target.w_gain.size()) targets.back()["w_gain"] = vector_json(design.target.w_gain);
  }
  j["targets"] = targets;
  j["poles"] = fmt::format(
      "predicted: eq. (33) in continuous time without passive forces; linearized: the continuous "
      "law on this model (its passive forces); sampled: the law sampled every {} s and held "
      "over the model's step, what a run's decay follows",
      design_.timestep);
  j["max_abs_u"] = max_u_joint_.size() ? max_u_joint_.maxCoeff() : 0.0;
  j["max_abs_u_joint"] = vector_json(max_u_joint_);
  j["min_h_ratio"] = number_or_null(min_h_ratio_);
  j["singular"] = singular_;
  if (singular_) {
    j["singular_time"] = singular_time_;
    j["singular_state"] = vector_json(singular_state_);
    j["singular_h_ratio"] = singular_ratio_;
  }
  j["singular_steps"] = singular_steps_;
  j["saturated_steps"] = saturated_steps_;
  j["max_abs_u_commanded"] = max_commanded_;
  for (const auto& [key, value] : added_.items()) j[key] = value;
  return j;
}

}  // namespace gymsim
