// States of a scenario's closed loop at given times, for pictures.
//
// The physics is that of `gymsim run`: the same step grid (the model's timestep, holds ended
// exactly, section crossings located), the same controller calls. The state at a time inside a
// step is integrated from the step's start with the input held over that step (one fractional
// RK4 step, as Simulator lands on any limit); nothing is interpolated, and the trajectory
// itself is not perturbed by the sample times. Frame k of a video is the state at exactly
// t = k / fps (frame_times), not "time since the last frame > 1/fps", which drifts.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/control/controller.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// The closed loop (run_closed_loop, with the controller's report) from the scenario's initial
// state to `duration`, calling on_step after every step.
RunResult simulate_steps(const Scenario& scenario, Controller& controller, double duration,
                         const std::function<void(const MotionStep&)>& on_step,
                         const Progress& progress = {}, const Interrupt& interrupt = {});

// One instant as a picture shows it.
struct MotionState {
  double t = 0;
  Eigen::VectorXd qpos, qvel, u;
  long revolutions = 0, sections = 0;
  bool active = false;
  Eigen::VectorXd last_pulse;
  double last_pulse_t = 0;
};

// The state at t in [step.t0, step.t1]: the ends as they are, inner times by one fractional
// step from step.t0 with step.u held. One per thread.
class StepInterpolant {
 public:
  explicit StepInterpolant(const Scenario& scenario);
  void state_at(const MotionStep& step, double t, MotionState& out);

 private:
  Simulator sim_;
};

// The loop with states at the given times (ascending, within [0, duration]): at(i, state) for
// times[i]. `observers` watch the same loop, and have seen everything up to a time (the
// crossing located there included) before at() is called for it.
RunResult simulate_at(const Scenario& scenario, Controller& controller, double duration,
                      const std::vector<double>& times,
                      const std::function<void(size_t, const MotionState&)>& at,
                      const Progress& progress = {}, const Interrupt& interrupt = {},
                      const Observers& observers = {});

// Frame times k / fps in [from, duration): k = ceil(from fps) .. ceil(duration fps) - 1, every
// `every`-th of them (a video played `every` times faster than simulated time).
std::vector<double> frame_times(double from, double duration, int fps, int every = 1);

}  // namespace gymsim
