// Pictures of a scenario's motion: an H.264 MP4, PNG stills and the
// multi-exposure stick diagram of one period (paper 1, Fig. 5c, 6c, 8c).
//
// The physics is that of `gymsim run`: the same step grid (the model's
// timestep, holds ended exactly, section crossings located), the same
// controller calls. Frame k is the state at exactly t = k / fps: when a frame
// time falls inside a step, the state there is integrated from the step's start
// with the input held over that step (one fractional RK4 step, as Simulator
// lands on any limit). Nothing is interpolated and the trajectory itself is not
// perturbed by the frame times.
//
// The loop is run_closed_loop (plugins/run.cc) itself, watched step by step through
// RunSink::step (MotionStep, plugins/run.h).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "plugins/controller.h"
#include "plugins/offscreen_renderer.h"
#include "plugins/run.h"
#include "plugins/scenario.h"
#include "plugins/video_encoder.h"

namespace gymsim {

// The closed loop (run_closed_loop) from the scenario's initial state to `duration`, calling
// on_step after every step.
RunResult simulate_steps(const Scenario& scenario, Controller& controller, double duration,
                         const std::function<void(const MotionStep&)>& on_step,
                         const Progress& progress = {});

// One instant as a picture shows it.
struct MotionState {
  double t = 0;
  Eigen::VectorXd qpos, qvel, u;
  long revolutions = 0, sections = 0;
  bool active = false;
  Eigen::VectorXd last_hold;
  double last_hold_t = 0;
};

// The state at t in [step.t0, step.t1]: the ends as they are, inner times by
// one fractional step from step.t0 with step.u held. One per thread.
class StepInterpolant {
 public:
  explicit StepInterpolant(const Scenario& scenario);
  void state_at(const MotionStep& step, double t, MotionState& out);

 private:
  Simulator sim_;
};

// The loop with states at the given times (ascending, within [0, duration]):
// at(i, state) for times[i].
RunResult simulate_at(const Scenario& scenario, Controller& controller, double duration,
                      const std::vector<double>& times,
                      const std::function<void(size_t, const MotionState&)>& at,
                      const Progress& progress = {});

// Frame times k / fps in [from, duration): k = ceil(from fps) .. ceil(duration fps) - 1.
std::vector<double> frame_times(double from, double duration, int fps);

// The overlay text: time, revolutions, controller state, torques, last pulse;
// one short column for pictures narrower than 640 pixels.
Overlay overlay_text(const mjModel* m, const std::string& controller, const MotionState& s,
                     int width = 1280);

struct RecordSettings {
  double duration = 10;  // duration = 10: simulated time from t = 0 [s]
  double from = 0;       // from = 0: time of the first frame [s]
  int fps = 60;          // fps = 60: frames per second of simulated time
  std::string video;     // video = "": the MP4 to write ("" for none)
  std::string snapshot;  // snapshot = "": a PNG of one frame ("" for none)
  double snapshot_time = std::numeric_limits<double>::quiet_NaN();  // [s]; NaN: `from`
  RenderSettings render = fast_render();
  EncoderSettings encoder = fast_encoder();
  int queue = 4;  // queue = 4: frames between drawing and the encoder thread (0: no thread)

  // The shipped speed settings (measured in tools/bench_render.cc): a stick picture
  // needs no 4x multisampling or 28-facet capsules, and flat colours encode fast.
  static RenderSettings fast_render();
  static EncoderSettings fast_encoder();

  void validate() const;  // throws std::invalid_argument
};

// the run's result (its wall_seconds: the whole job, encoding included) and the video's
struct RecordResult : RunResult {
  long frames = 0;          // frames written to the video
  double ms_per_frame = 0;  // wall time per video frame [ms]
  long long bytes = 0;      // size of the video file
  std::string encoder;      // the H.264 encoder used (libx264)
};

// Renders the scenario's motion. Every output is written under NAME.partial and
// renamed when complete; a bad path or setting throws before any simulation.
RecordResult record(const Scenario& scenario, Controller& controller,
                    const RecordSettings& settings, const Progress& progress = {});

struct StickSettings {
  double duration =
      10;  // duration = 10: simulated time; the last full revolution before it is drawn [s]
  int instants = 16;  // instants = 16: poses evenly spaced over that revolution
  double thin = 0.5;  // thin = 0.5: link and joint radii relative to the video's
  std::string path;   // the PNG to write
  RenderSettings render;

  void validate() const;  // throws std::invalid_argument
};

struct StickResult : RunResult {
  double t_from = 0, t_to = 0;  // the revolution drawn: two successive section crossings [s]
  int instants = 0;
};

// The multi-exposure stick diagram of the last full revolution (between the
// last two section crossings) within `duration`. Throws std::runtime_error if
// the run has fewer than two crossings.
StickResult draw_stick(const Scenario& scenario, Controller& controller,
                       const StickSettings& settings, const Progress& progress = {});

}  // namespace gymsim
