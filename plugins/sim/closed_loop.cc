#include "plugins/sim/closed_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "plugins/mujoco/chain.h"
#include "plugins/sim/constraint_ledger.h"
#include "plugins/sim/settle_clock.h"

namespace gymsim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double largest(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// samples fall on step ends, so an interval that is not a whole number of steps h is rounded up
// to one (else the samples would sit irregularly: 0.006, 0.010, 0.016 s for 5 ms and h = 2 ms)
double sample_interval(double log_dt, double h) {
  if (!(log_dt > 0) || !(h > 0)) return log_dt;
  const double steps = log_dt / h;
  if (std::abs(steps - std::round(steps)) <= 1e-9 * std::max(1.0, steps)) return log_dt;
  return std::ceil(steps) * h;
}

// One run of the loop. The state a run carries from step to step (the held input, the end of
// the hold, the last section state, the next sample time) lives here, in one place.
class Loop {
 public:
  Loop(const RunSpec& spec, ControlLaw law, const Observers& observers)
      : spec_(spec),
        law_(law),
        observers_(observers),
        sim_(spec.model, spec.section, Crossings::observe),
        converged_{spec.settings.converge_tol},
        log_dt_(sample_interval(spec.settings.log_dt, spec.model->opt.timestep)) {
    sim_.set_interrupt(spec.interrupt);
    if (ConstraintLedger::needed(spec.model)) {
      ledger_.emplace(spec.model, spec.section.joint);
      observers_.push_back(&*ledger_);
    }
  }

  RunResult run(const Progress& progress);

 private:
  StepLaw* step_law_now();              // the law sampled at this step's start, if any
  bool sample_step_law(StepLaw& law);   // false: the run ends before the step
  void hold(const Eigen::VectorXd& u);  // the input from now on: commanded u, saturated
  void watch_start();
  void watch_end(StepStatus status);
  void end_hold();
  Pulse at_crossing();      // the section law's pulse; ends the step at the crossing if it acts
  bool cross(Pulse pulse);  // true: the run ends (converged when asked to stop there, or escaped)
  bool stop_at(const SectionRecord& rec);  // the settings' stop conditions at a crossing
  void log_sample(bool force);
  void finish();

  const RunSpec& spec_;
  ControlLaw law_;
  Observers observers_;  // the caller's, and the constraint ledger for a model with limits
  std::optional<ConstraintLedger> ledger_;
  Simulator sim_;
  RunResult r_;
  Eigen::VectorXd u_;          // the input held now [N m]
  double hold_until_ = kInf;   // the end of the section law's pulse [s]
  bool pulse_held_ = false;    // a section law's pulse is held now
  Eigen::VectorXd previous_;   // the last section state (q, qd)
  double next_log_ = 0;        // the next trajectory sample [s]
  SettleClock converged_;      // step_norm below converge_tol since [s]
  int below_ = 0, above_ = 0;  // crossings in a row below converge_tol, at or above escape_norm
  MotionStep step_;
  StepCommand command_;
  double log_dt_;  // the trajectory's sample interval, a whole number of steps
};

RunResult Loop::run(const Progress& progress) {
  ProgressClock report;
  sim_.set_state(0.0, spec_.qpos0, spec_.qvel0);
  auto* section_law = std::get_if<SectionLaw*>(&law_);
  const std::vector<std::string> names =
      section_law ? (*section_law)->log_names() : std::vector<std::string>{};
  for (RunObserver* o : observers_) o->begin(names);
  if (log_dt_ != spec_.settings.log_dt) {
    r_.notes.push_back("run.log_dt = " + std::to_string(spec_.settings.log_dt) +
                       " s is not a whole number of model steps; the trajectory is sampled every " +
                       std::to_string(log_dt_) + " s");
  }
  for (const std::string& c : nonsmooth_constraints(spec_.model))
    r_.notes.push_back("MuJoCo simulates it, but no law or prediction here models it: " + c);
  r_.energy_start = sim_.energy();
  hold(Eigen::VectorXd::Zero(sim_.actuation().size()));  // applied: zero, or a range's nearest
  log_sample(true);

  const double duration = spec_.settings.duration;
  while (sim_.time() < duration) {
    if (StepLaw* step_law = step_law_now()) {
      if (!sample_step_law(*step_law)) break;
    }
    watch_start();
    const StepStatus status = sim_.step(std::min(duration, hold_until_));
    if (status == StepStatus::diverged) {
      r_.status = RunStatus::diverged;
      r_.message = sim_.divergence();
      break;
    }
    Pulse pulse;
    if (status == StepStatus::crossed) pulse = at_crossing();
    ++r_.steps;
    if (sim_.saturates()) ++r_.saturated_steps;
    watch_end(status);
    end_hold();
    if (status == StepStatus::crossed) {
      if (cross(std::move(pulse))) break;
    } else {
      log_sample(false);
    }
    if (progress && report.due()) progress(sim_.time(), duration, r_.sections);
  }
  finish();
  return r_;
}

// a step law; a section law's law between crossings while it holds no pulse
StepLaw* Loop::step_law_now() {
  if (auto* step_law = std::get_if<StepLaw*>(&law_)) return *step_law;
  auto* section_law = std::get_if<SectionLaw*>(&law_);
  if (section_law && !pulse_held_) return (*section_law)->between_crossings();
  return nullptr;
}

// the law is committed between steps and its input held over the step
bool Loop::sample_step_law(StepLaw& law) {
  const mjData* stages = sim_.begin_step();
  if (!stages) {
    r_.status = RunStatus::diverged;
    r_.message = sim_.divergence();
    return false;
  }
  const StepState state{sim_.time(), sim_.qpos(), sim_.qvel(), *stages};
  law.at_step(state, command_);
  for (RunObserver* o : observers_) o->law_output(state, command_);
  if (!command_.stop.empty()) {
    r_.status = RunStatus::stopped;
    r_.message = command_.stop;
    return false;
  }
  hold(command_.u);
  step_.active = largest(u_) > 0;
  return true;
}

void Loop::hold(const Eigen::VectorXd& u) {
  sim_.set_torque(u);
  u_ = u;
  r_.max_abs_u_commanded = std::max(r_.max_abs_u_commanded, largest(u_));
  r_.max_abs_u = std::max(r_.max_abs_u, largest(sim_.torque()));
}

void Loop::watch_start() {
  step_.t0 = sim_.time();
  step_.qpos0 = sim_.qpos();
  step_.qvel0 = sim_.qvel();
  step_.revolutions0 = sim_.revolutions();
  step_.u = sim_.torque();
}

void Loop::watch_end(StepStatus status) {
  step_.t1 = sim_.time();
  step_.qpos1 = sim_.qpos();
  step_.qvel1 = sim_.qvel();
  step_.revolutions1 = sim_.revolutions();
  step_.crossed = status == StepStatus::crossed;
  step_.t_cross = step_.crossed ? sim_.last_crossing().t : step_.t1;
  step_.sections = r_.sections + (step_.crossed ? 1 : 0);
  for (RunObserver* o : observers_) o->step(step_);
}

// a pulse ends exactly here: zero input from now on
void Loop::end_hold() {
  if (sim_.time() < hold_until_) return;
  hold(Eigen::VectorXd::Zero(u_.size()));
  hold_until_ = kInf;
  pulse_held_ = false;
}

// The section law's update at the crossing the step passed. A pulse that acts (a non-zero
// input held for a time) starts at the crossing: the step ends there (Simulator::
// end_step_at_crossing). Otherwise the step stays whole, as MuJoCo took it: the section only
// observes. Without a section law the input goes on as it is.
Pulse Loop::at_crossing() {
  Pulse pulse;
  auto* section_law = std::get_if<SectionLaw*>(&law_);
  if (!section_law) {
    pulse.u = u_;
    return pulse;
  }
  pulse = (*section_law)->at_section(r_.sections + 1, sim_.last_crossing());
  if (!(pulse.duration > 0) || !(largest(pulse.u) > 0)) {
    pulse.u.setZero(u_.size());
    pulse.duration = 0;  // zero from here, or the law between crossings from the next step
    return pulse;
  }
  sim_.end_step_at_crossing();
  ++r_.split_steps;
  return pulse;
}

bool Loop::cross(Pulse pulse) {
  const Crossing& x = sim_.last_crossing();
  SectionRecord rec = section_record(++r_.sections, x, previous_);
  // the pulse held from the crossing (at_crossing); one of no duration holds nothing
  const bool section_law = std::holds_alternative<SectionLaw*>(law_);
  hold(pulse.duration > 0 ? pulse.u : Eigen::VectorXd::Zero(u_.size()));
  pulse_held_ = section_law && pulse.duration > 0;
  hold_until_ = pulse.duration > 0 ? x.t + pulse.duration : kInf;
  step_.active = pulse.active;
  if (largest(u_) > 0) {
    step_.last_pulse = sim_.torque();
    step_.last_pulse_t = sim_.time();
  }
  rec.u = sim_.torque();
  rec.active = pulse.active;
  rec.saturated = pulse.saturated || sim_.saturates();
  rec.log = std::move(pulse.log);
  r_.step_norm = rec.step_norm;
  converged_.sample(rec.t, rec.step_norm);
  r_.t_converged = converged_.settled() ? converged_.since : -1;
  r_.fixed_point = previous_;
  for (RunObserver* o : observers_) o->section(rec);
  log_sample(sim_.time() == x.t);  // a step split at the crossing: its state is sampled
  return stop_at(rec);
}

bool Loop::stop_at(const SectionRecord& rec) {
  const ClosedLoopSettings& s = spec_.settings;
  below_ = rec.step_norm < s.converge_tol ? below_ + 1 : 0;
  above_ = rec.step_norm >= s.escape_norm ? above_ + 1 : 0;
  if (above_ >= std::max(1, s.escape_sections)) {
    r_.status = RunStatus::escaped;
    r_.message =
        fmt::format("step_norm at or above {:g} on {} crossings in a row (by t = {:.2f} s)",
                    s.escape_norm, above_, rec.t);
    return true;
  }
  return s.stop_when_converged && below_ >= std::max(1, s.converge_sections);
}

void Loop::log_sample(bool force) {
  if (!force && sim_.time() + 1e-12 < next_log_) return;
  if (!observers_.empty()) {
    const Eigen::VectorXd qpos = sim_.qpos(), qvel = sim_.qvel();
    for (RunObserver* o : observers_)
      o->sample(sim_.time(), qpos, qvel, sim_.torque(), u_, sim_.revolutions());
  }
  const double log_dt = log_dt_;
  next_log_ = log_dt > 0 ? (std::floor(sim_.time() / log_dt + 1e-9) + 1) * log_dt : sim_.time();
}

void Loop::finish() {
  r_.t_end = sim_.time();
  r_.revolutions = sim_.revolutions();
  r_.energy_end = sim_.energy();
  r_.converged = r_.status == RunStatus::ok && std::isfinite(r_.step_norm) &&
                 r_.step_norm < spec_.settings.converge_tol;
  r_.final_state.resize(2 * spec_.model->nq);
  r_.final_state << sim_.qpos(), sim_.qvel();
  for (RunObserver* o : observers_) o->end(r_);
}

}  // namespace

SectionRecord section_record(long k, const Crossing& x, Eigen::VectorXd& previous) {
  SectionRecord rec;
  rec.k = k;
  rec.t = x.t;
  rec.qpos = x.qpos;
  rec.qvel = x.qvel;
  Eigen::VectorXd state(x.qpos.size() + x.qvel.size());
  state << x.qpos, x.qvel;
  rec.step_norm = previous.size() ? (state - previous).norm() : kNaN;
  previous = std::move(state);
  return rec;
}

RunResult run_closed_loop(const RunSpec& spec, ControlLaw law, const Observers& observers,
                          const Progress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  RunResult r = Loop(spec, law, observers).run(progress);
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return r;
}

}  // namespace gymsim
