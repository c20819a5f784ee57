// Videos of a scenario's motion: an H.264 MP4 of frames at t = k / fps, and PNG snapshots.
//
// The motion is the closed loop of `gymsim run` (render/motion_sampler.h), drawn off-screen
// (render/offscreen_renderer.h) with live plots (render/insets.h) and encoded on a thread of its
// own behind a queue of frames (render/encoder_thread.h).
#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "plugins/base/progress.h"
#include "plugins/control/controller.h"
#include "plugins/render/offscreen_renderer.h"
#include "plugins/render/stick_figure.h"
#include "plugins/render/video_encoder.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

// A render's settings; what each means is render_doc()'s (the command's arguments are these
// fields), the rest below.
struct RecordSettings {
  double duration = ClosedLoopSettings{}.duration;  // [s], the run's
  double from = 0;                                  // [s]
  int fps = EncoderSettings{}.fps;                  // the encoder's
  std::string video;                                // "": none
  std::string snapshot;                             // "": none
  double trail = 1;                                 // [s]
  int speed = 1;
  double snapshot_time = std::numeric_limits<double>::quiet_NaN();  // [s]; NaN: `from`
  RenderSettings render = fast_render();
  EncoderSettings encoder = fast_encoder();
  int queue = 4;                // frames between drawing and the encoder thread (0: no thread)
  std::string plots = "auto";   // render/insets.h
  double plot_window = 10;      // time the torques inset shows [s]
  std::string style = "video";  // "stick": render/stick_figure.h, not bound by the off-screen
                                // buffer
  int stick_instants = StickTrail{}.instants;
  double stick_every = 0.05;  // [s], in whole frames

  // The shipped speed settings (measured in tools/bench_render.cc): a stick picture needs no
  // 4x multisampling or 28-facet capsules, and flat colours encode fast.
  static RenderSettings fast_render();
  static EncoderSettings fast_encoder();

  void validate() const;  // throws FieldError
  // the picture's settings for the model (a 3-D picture: RenderSettings::validate; a stick
  // figure: its size); throws FieldError
  void validate_picture(const mjModel* m) const;
  // the stick style's trail: `stick_every` rounded to a whole number of frames, at least one
  StickTrail stick_trail() const;
  // `encoder` with the picture's size and the frame rate
  EncoderSettings video_encoder() const;
};

// the run's result (its wall_seconds: the whole job, encoding included) and the video's
struct RecordResult : RunResult {
  long frames = 0;                  // frames written to the video
  double ms_per_frame = 0;          // wall time per video frame [ms]
  long long bytes = 0;              // size of the video file
  std::string encoder;              // the H.264 encoder used (libx264)
  std::vector<Trail::Point> trail;  // the toes' path drawn in the last frame, oldest first
};

// Renders the scenario's motion. Every output is written under a temporary name and renamed when
// complete; a bad path or setting throws before any simulation.
RecordResult record(const Scenario& scenario, Controller& controller,
                    const RecordSettings& settings, const Progress& progress = {},
                    const Interrupt& interrupt = {});

// The summary a render reports: the run's (summary_json), the picture's size, the video's
// frames, encoder, bytes and time per frame, the snapshot's time.
nlohmann::json record_summary_json(const Scenario& scenario, const RecordResult& result,
                                   const RecordSettings& settings);

// render: scenario, duration, set, out (the video), from, fps, size, scene, trail, speed, crf,
// snapshot, snapshot_time, overlay, plots, compare, compare_set, style, stick_instants,
// stick_every
const CommandDoc& render_doc();

// A run in a picture of several: its scenario, its controller (used for this run only) and the
// title over its pane (the controller's title).
struct RecordedRun {
  const Scenario* scenario;
  Controller* controller;
  std::string label;
};

// Several runs side by side, the first on the left, on one frame clock and one camera rule, each
// pane the picture's width shared out (1280x720 for two: two panes of 640x720). The first run
// drives the video (its result is returned, and its run ends it); the others are simulated
// first and their results go to `others`, in order.
RecordResult record_side_by_side(const std::vector<RecordedRun>& runs,
                                 const RecordSettings& settings, const Progress& progress = {},
                                 const Interrupt& interrupt = {},
                                 std::vector<RunResult>* others = nullptr);

}  // namespace gymsim
