#include "plugins/render/motion_sampler.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

void copy_step_state(const MotionStep& step, bool end, MotionState& out) {
  out.t = end ? step.t1 : step.t0;
  out.qpos = end ? step.qpos1 : step.qpos0;
  out.qvel = end ? step.qvel1 : step.qvel0;
  out.revolutions = end ? step.revolutions1 : step.revolutions0;
}

// the closed loop of `gymsim run` up to `duration`, keeping no trajectory samples
RunResult run_for_pictures(const Scenario& scenario, Controller& controller, double duration,
                           const Observers& observers, const Progress& progress,
                           const Interrupt& interrupt) {
  return run_scenario(scenario, controller, observers, progress, {duration, false, interrupt});
}

// The states at the frame times of each step, handed to at(); those of a step that crossed the
// section, from the crossing on, wait for the crossing's record, so that the observers before
// this one have seen it.
class FrameWatcher final : public RunObserver {
 public:
  FrameWatcher(const Scenario& scenario, const std::vector<double>& times, size_t next,
               const std::function<void(size_t, const MotionState&)>& at)
      : interpolant_(scenario), times_(times), next_(next), at_(at) {}

  void step(const MotionStep& step) override {
    for (; next_ < times_.size() && times_[next_] <= step.t1; ++next_) {
      interpolant_.state_at(step, times_[next_], state_);
      if (step.crossed && times_[next_] >= step.t_cross) {
        pending_.emplace_back(next_, state_);
      } else {
        at_(next_, state_);
      }
    }
  }
  void section(const SectionRecord&) override {
    for (const auto& [i, state] : pending_) at_(i, state);
    pending_.clear();
  }

 private:
  StepInterpolant interpolant_;
  const std::vector<double>& times_;
  size_t next_;
  const std::function<void(size_t, const MotionState&)>& at_;
  MotionState state_;
  std::vector<std::pair<size_t, MotionState>> pending_;
};

}  // namespace

RunResult simulate_steps(const Scenario& scenario, Controller& controller, double duration,
                         const std::function<void(const MotionStep&)>& on_step,
                         const Progress& progress, const Interrupt& interrupt) {
  // an observer that watches the steps and keeps nothing else
  class StepWatcher final : public RunObserver {
   public:
    explicit StepWatcher(const std::function<void(const MotionStep&)>& f) : f_(f) {}
    void step(const MotionStep& step) override { f_(step); }

   private:
    const std::function<void(const MotionStep&)>& f_;
  } watcher(on_step);
  return run_for_pictures(scenario, controller, duration, {&watcher}, progress, interrupt);
}

StepInterpolant::StepInterpolant(const Scenario& scenario)
    : sim_(scenario.model.get(), [&] {
        Section s = scenario.section();
        s.enabled = false;  // a partial step never ends early on the section
        return s;
      }()) {}

void StepInterpolant::state_at(const MotionStep& step, double t, MotionState& out) {
  if (!(t >= step.t0 && t <= step.t1)) throw std::logic_error("state_at: t is outside the step");
  if (t == step.t0 || t == step.t1) {
    copy_step_state(step, t == step.t1, out);
  } else {
    sim_.set_state(step.t0, step.qpos0, step.qvel0);
    sim_.set_torque(step.u);
    if (sim_.step(t) == StepStatus::diverged) throw std::runtime_error(sim_.divergence());
    out.t = t;
    out.qpos = sim_.qpos();
    out.qvel = sim_.qvel();
    out.revolutions = step.revolutions0;
  }
  out.u = step.u;
  // the step's crossing belongs to the states from its time on
  out.sections = step.sections - (step.crossed && t < step.t_cross ? 1 : 0);
  out.active = step.active;
  out.last_pulse = step.last_pulse;
  out.last_pulse_t = step.last_pulse_t;
}

RunResult simulate_at(const Scenario& scenario, Controller& controller, double duration,
                      const std::vector<double>& times,
                      const std::function<void(size_t, const MotionState&)>& at,
                      const Progress& progress, const Interrupt& interrupt,
                      const Observers& observers) {
  for (size_t i = 0; i < times.size(); ++i) {
    if (!(times[i] >= 0 && times[i] <= duration) || (i && times[i] < times[i - 1]))
      throw std::invalid_argument("simulate_at: times must ascend within [0, duration]");
  }
  MotionState state;
  size_t next = 0;
  // times at the start
  for (; next < times.size() && times[next] <= 0; ++next) {
    state.t = 0;
    state.qpos = scenario.initial_qpos();
    state.qvel = scenario.initial_qvel();
    state.u = Eigen::VectorXd::Zero(scenario.chain.n - 1);
    at(next, state);
  }
  FrameWatcher watcher(scenario, times, next, at);
  Observers all = observers;
  all.push_back(&watcher);  // last: the others have seen each step and crossing first
  return run_for_pictures(scenario, controller, duration, all, progress, interrupt);
}

std::vector<double> frame_times(double from, double duration, int fps, int every) {
  if (fps <= 0) throw FieldError("fps", "must be positive");
  if (every <= 0) throw FieldError("speed", "must be positive");
  const double eps = 1e-9;  // k / fps within a nanosecond of a bound counts as on it
  const long k0 = static_cast<long>(std::ceil(from * fps - eps));
  const long k1 = static_cast<long>(std::ceil(duration * fps - eps));
  std::vector<double> t;
  for (long k = std::max(0L, k0); k < k1; k += every) t.push_back(static_cast<double>(k) / fps);
  return t;
}

}  // namespace gymsim
