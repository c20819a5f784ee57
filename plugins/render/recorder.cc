#include "plugins/render/recorder.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <vector>

#include "plugins/base/atomic_file.h"
#include "plugins/base/field_error.h"
#include "plugins/render/encoder_thread.h"
#include "plugins/render/insets.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/overlay.h"
#include "plugins/render/png_file.h"
#include "plugins/render/stick_figure.h"
#include "plugins/sim/parallel.h"

namespace gymsim {
namespace {

using Clock = std::chrono::steady_clock;

// The times to draw: the video's frames and the snapshot's time among them.
struct FramePlan {
  enum : unsigned char { kFrame = 1, kSnapshot = 2 };
  std::vector<double> times;
  std::vector<unsigned char> kinds;  // kFrame, kSnapshot or both, per time
  double duration = 0;               // simulated up to here [s]
};

FramePlan plan_frames(const RecordSettings& s) {
  FramePlan p;
  if (!s.video.empty()) p.times = frame_times(s.from, s.duration, s.fps, s.speed);
  p.kinds.assign(p.times.size(), FramePlan::kFrame);
  const double snapshot_time = std::isnan(s.snapshot_time) ? s.from : s.snapshot_time;
  if (!s.snapshot.empty()) {
    const auto it = std::lower_bound(p.times.begin(), p.times.end(), snapshot_time);
    const auto at = p.kinds.begin() + (it - p.times.begin());
    if (it != p.times.end() && *it == snapshot_time) {
      *at |= FramePlan::kSnapshot;
    } else {
      p.kinds.insert(at, FramePlan::kSnapshot);
      p.times.insert(it, snapshot_time);
    }
  }
  p.duration = s.video.empty() ? snapshot_time : s.duration;
  return p;
}

// the trail's times of every picture of the plan, merged in as kind 0
void add_trail_times(const StickTrail& trail, FramePlan& p) {
  std::vector<double> all = p.times;
  for (double t : p.times) {
    const std::vector<double> earlier = trail.times(t);
    all.insert(all.end(), earlier.begin(), earlier.end());
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  std::vector<unsigned char> kinds(all.size(), 0);
  for (size_t i = 0, j = 0; i < all.size(); ++i)
    if (j < p.times.size() && p.times[j] == all[i]) kinds[i] = p.kinds[j++];
  p.times = std::move(all);
  p.kinds = std::move(kinds);
}

// the width of pane i of `count` side by side in a picture `width` wide
int pane_width(int width, int i, int count) { return width * (i + 1) / count - width * i / count; }

// One run's part of the picture: its renderers (the video's, fast settings; the snapshot's, full
// quality) and the toes' trail, or in the stick style the stick figure that draws both.
struct Pane {
  std::unique_ptr<OffscreenRenderer> video, still;
  std::unique_ptr<StickFigure> stick;
  Trail trail;
  std::vector<unsigned char> rgb;  // this pane's pixels (RGB or RGBA), when there are several

  // the video's or the snapshot's renderer
  using Renderer = std::unique_ptr<OffscreenRenderer> Pane::*;
  int width(Renderer which) const { return stick ? stick->width() : (this->*which)->width(); }
  int height(Renderer which) const { return stick ? stick->height() : (this->*which)->height(); }
  // draws the state (with its overlay and the trail) and reads the picture into `out` (the stick
  // figure's, RGB)
  void draw(Renderer which, const MotionState& state, const Overlay& overlay, FramePixels pixels,
            unsigned char* out) {
    if (stick) {
      stick->draw(state.t, state.qpos);
      stick->read(out);
      return;
    }
    (this->*which)->draw(state.qpos, overlay, trail.enabled() ? &trail : nullptr);
    (this->*which)->read(out, pixels);
  }
};

// The outputs, opened before any simulation (a bad path fails first): the video's encoder with
// its encoder thread, the snapshot's file, and one pane per run, side by side, the picture's
// width shared between them.
class Outputs {
 public:
  Outputs(const std::vector<const Scenario*>& runs, const RecordSettings& s) {
    // the video's frames as the renderer holds them (RGBA: read without conversion); the stick
    // figure draws RGB
    video_pixels_ = s.style == "stick" ? FramePixels::rgb : FramePixels::rgba;
    if (!s.video.empty()) {
      EncoderSettings es = s.video_encoder();
      es.pixels = video_pixels_;
      encoder_ = std::make_unique<VideoEncoder>(s.video, es);
    }
    if (!s.snapshot.empty()) snapshot_ = std::make_unique<AtomicFile>(s.snapshot);
    const int count = static_cast<int>(runs.size());
    for (int i = 0; i < count; ++i) {
      Pane& p = panes_.emplace_back(Pane{nullptr, nullptr, nullptr, Trail(s.trail), {}});
      RenderSettings fast = s.render, quality;
      fast.width = pane_width(s.render.width, i, count);
      quality.width = fast.width;
      quality.height = s.render.height;
      quality.scene = s.render.scene;
      if (s.style == "stick") {
        p.stick = std::make_unique<StickFigure>(runs[i]->model.get(), runs[i]->chain, fast,
                                                s.stick_trail());
        continue;
      }
      if (encoder_)
        p.video = std::make_unique<OffscreenRenderer>(runs[i]->model.get(), runs[i]->chain, fast);
      if (snapshot_)
        p.still =
            std::make_unique<OffscreenRenderer>(runs[i]->model.get(), runs[i]->chain, quality);
    }
    if (encoder_) {
      pixels_.resize(encoder_->frame_bytes());
      if (s.queue > 0) pipe_ = std::make_unique<EncoderThread>(*encoder_, pixels_.size(), s.queue);
    }
  }

  // the runs' states at one of the plan's times, with their overlays
  void draw(unsigned char kind, const std::vector<const MotionState*>& states,
            const std::vector<Overlay>& overlays) {
    for (size_t i = 0; i < panes_.size(); ++i) {
      Pane& p = panes_[i];
      if (p.stick) p.stick->remember(states[i]->t, states[i]->qpos);
      // the trail: the toes at the video's frames (a snapshot between frames adds none)
      if (kind & FramePlan::kFrame && p.video && p.trail.enabled())
        p.trail.add(states[i]->t, p.video->toes(states[i]->qpos));
    }
    if (kind & FramePlan::kSnapshot) {
      std::vector<unsigned char> rgb(pixels_size(&Pane::still, FramePixels::rgb));
      compose(&Pane::still, states, overlays, FramePixels::rgb, rgb.data());
      write_png(*snapshot_, width(&Pane::still), panes_[0].height(&Pane::still), rgb.data());
    }
    if (!(kind & FramePlan::kFrame)) return;
    if (pipe_) {
      compose(&Pane::video, states, overlays, video_pixels_, pipe_->acquire());
      pipe_->submit();
    } else {
      compose(&Pane::video, states, overlays, video_pixels_, pixels_.data());
      encoder_->add_frame(pixels_.data());
    }
  }

  const Trail& trail() const { return panes_[0].trail; }

  // the snapshot still open: the run ended before its time
  bool snapshot_missing() const { return snapshot_ && snapshot_->get(); }

  // encodes what is queued and closes the video; its frames, encoder and size into r
  void finish(const std::string& path, RecordResult& r) {
    if (!encoder_) return;
    if (pipe_) pipe_->drain();
    pipe_.reset();
    encoder_->finish();
    r.frames = encoder_->frames();
    r.encoder = encoder_->encoder_name();
    std::error_code ec;
    r.bytes = static_cast<long long>(std::filesystem::file_size(path, ec));
  }

 private:
  using Renderer = Pane::Renderer;

  int width(Renderer which) const {
    int w = 0;
    for (const Pane& p : panes_) w += p.width(which);
    return w;
  }
  size_t pixels_size(Renderer which, FramePixels pixels) const {
    return frame_bytes(pixels, width(which), panes_[0].height(which));
  }

  // draws each pane and puts them side by side into `out` (rows bottom first, as GL reads them)
  void compose(Renderer which, const std::vector<const MotionState*>& states,
               const std::vector<Overlay>& overlays, FramePixels pixels, unsigned char* out) {
    if (panes_.size() == 1) {
      panes_[0].draw(which, *states[0], overlays[0], pixels, out);
      return;
    }
    for (size_t i = 0; i < panes_.size(); ++i) {
      Pane& p = panes_[i];
      p.rgb.resize(frame_bytes(pixels, p.width(which), p.height(which)));
      p.draw(which, *states[i], overlays[i], pixels, p.rgb.data());
    }
    const size_t bytes = static_cast<size_t>(bytes_per_pixel(pixels));
    const size_t row = bytes * width(which);
    size_t left = 0;
    for (Pane& p : panes_) {
      const size_t pane_row = bytes * p.width(which);
      for (int y = 0; y < p.height(which); ++y)
        std::copy_n(p.rgb.data() + y * pane_row, pane_row, out + y * row + left);
      left += pane_row;
    }
  }

  std::unique_ptr<VideoEncoder> encoder_;
  std::unique_ptr<AtomicFile> snapshot_;
  std::vector<Pane> panes_;
  std::unique_ptr<EncoderThread> pipe_;
  std::vector<unsigned char> pixels_;
  FramePixels video_pixels_ = FramePixels::rgb;
};

}  // namespace

RenderSettings RecordSettings::fast_render() {
  RenderSettings r;
  r.samples = 0;  // 4x multisampling triples llvmpipe's time per frame
  r.slices = 16;
  return r;
}

EncoderSettings RecordSettings::fast_encoder() {
  EncoderSettings e;
  e.preset = "veryfast";
  e.tune = "animation";
  return e;
}

void RecordSettings::validate() const {
  if (!(duration > 0) || !std::isfinite(duration)) throw FieldError("duration", "must be positive");
  if (!(from >= 0) || !(from < duration)) throw FieldError("from", "must be in [0, duration)");
  if (fps <= 0 || fps > 1000) throw FieldError("fps", "must be in [1, 1000]");
  if (video.empty() && snapshot.empty())
    throw FieldError("video", "and `snapshot` are both empty: give a FILE.mp4 and/or a FILE.png");
  if (snapshot.empty() && !std::isnan(snapshot_time))
    throw FieldError("snapshot_time", "needs `snapshot` FILE.png");
  if (!snapshot.empty() && !std::isnan(snapshot_time) &&
      !(snapshot_time >= 0 && (video.empty() || snapshot_time < duration)))
    throw FieldError("snapshot_time", "must be in [0, duration)");
  if (queue < 0 || queue > 64) throw FieldError("queue", "must be in [0, 64]");
  if (!(trail >= 0 && trail <= 60)) throw FieldError("trail", "must be in [0, 60] s");
  if (speed < 1 || speed > 100) throw FieldError("speed", "must be a whole number in [1, 100]");
  if (style != "video" && style != "stick")
    throw FieldError("style", "'" + style + "': must be video or stick");
  if (stick_instants < 0 || stick_instants > 64)
    throw FieldError("stick_instants", "must be in [0, 64]");
  if (!(stick_every > 0 && stick_every <= 10))
    throw FieldError("stick_every", "must be in (0, 10] s");
  check_plots(plots);  // the names; whether they apply to the controller: in record()
  if (!(plot_window > 0) || !std::isfinite(plot_window))
    throw FieldError("plot_window", "must be a positive time [s]");
  if (!video.empty()) {
    check_video_path(video);
    video_encoder().validate();  // the picture's size as H.264 yuv420p takes it (even)
  }
}

void RecordSettings::validate_picture(const mjModel* m) const {
  if (style != "stick") {
    render.validate(m);
    return;
  }
  validate_stick_size(render.width, render.height);
  if (!(render.margin >= 1)) throw FieldError("margin", "must be at least 1");
}

StickTrail RecordSettings::stick_trail() const {
  StickTrail t;
  t.instants = stick_instants;
  t.fps = fps;
  t.stride = static_cast<int>(std::max(1L, std::lround(stick_every * fps)));
  return t;
}

EncoderSettings RecordSettings::video_encoder() const {
  EncoderSettings es = encoder;
  es.width = render.width;
  es.height = render.height;
  es.fps = fps;
  // a 3-D video's drawing needs cores too (llvmpipe's threads): libx264 gets half of them unless
  // told. Its own choice (1.5 frame threads per core) spends a third more CPU per frame waiting
  // on itself: on 2 cores 11.2 ms per frame against 12.6-17.0 ms (tools/bench_render.cc). The
  // stick figure's drawing is cheap: there the codec chooses.
  if (es.threads == 0 && style != "stick") es.threads = std::max(1, resolve_threads(0) / 2);
  return es;
}

namespace {

// a pane's overlay at `state`: the numbers (the torques among them unless an inset plots
// them), the insets, and its label as the title when there are several panes
Overlay pane_overlay(const Scenario& scenario, const Controller& controller, Insets& insets,
                     const MotionState& state, const std::string& label) {
  const std::vector<Plot>& plots = insets.plots();
  const bool torques =
      std::find(plots.begin(), plots.end(), Plot{Plot::Kind::torques}) == plots.end();
  Overlay overlay = overlay_text(scenario.model.get(), controller, state, torques);
  insets.add_to(state, overlay);
  overlay.title = label;
  return overlay;
}

}  // namespace

nlohmann::json record_summary_json(const Scenario& scenario, const RecordResult& r,
                                   const RecordSettings& s) {
  nlohmann::json j = summary_json(scenario, r);  // the run's keys, as gymsim run has them
  j["size"] = {s.render.width, s.render.height};
  j["style"] = s.style;
  if (s.style == "stick") {
    const StickTrail trail = s.stick_trail();
    j["stick_instants"] = trail.instants;
    j["stick_every"] = static_cast<double>(trail.stride) / trail.fps;
  }
  if (!s.video.empty()) {
    j["video"] = s.video;
    j["encoder"] = r.encoder;
    j["fps"] = s.fps;
    j["from"] = s.from;
    j["frames"] = r.frames;
    j["bytes"] = r.bytes;
    j["ms_per_frame"] = r.ms_per_frame;
  }
  if (!s.snapshot.empty()) {
    j["snapshot"] = s.snapshot;
    j["snapshot_time"] = std::isnan(s.snapshot_time) ? s.from : s.snapshot_time;
  }
  return j;
}

RecordResult record(const Scenario& scenario, Controller& controller, const RecordSettings& s,
                    const Progress& progress, const Interrupt& interrupt) {
  return record_side_by_side({{&scenario, &controller, ""}}, s, progress, interrupt);
}

RecordResult record_side_by_side(const std::vector<RecordedRun>& runs, const RecordSettings& s,
                                 const Progress& progress, const Interrupt& interrupt,
                                 std::vector<RunResult>* others) {
  const auto wall_start = Clock::now();
  s.validate();
  if (runs.empty() || runs.size() > 4) throw std::invalid_argument("side by side: 1 to 4 runs");
  const int count = static_cast<int>(runs.size());
  std::vector<const Scenario*> scenarios;
  std::vector<std::unique_ptr<Insets>> insets;  // each run's, fed by its own run
  for (int j = 0; j < count; ++j) {
    scenarios.push_back(runs[j].scenario);
    RecordSettings pane = s;
    pane.render.width = pane_width(s.render.width, j, count);
    pane.validate_picture(runs[j].scenario->model.get());
    insets.push_back(std::make_unique<Insets>(*runs[j].scenario, *runs[j].controller, s.plots,
                                              pane.render, s.plot_window));
  }
  Outputs out(scenarios, s);
  FramePlan plan = plan_frames(s);
  if (s.style == "stick") add_trail_times(s.stick_trail(), plan);
  // the runs on the right first, their states at the plan's times kept
  std::vector<std::vector<MotionState>> kept(runs.size());
  for (int j = 1; j < count; ++j) {
    kept[j].resize(plan.times.size());
    size_t reached = 0;
    const RunResult rj =
        simulate_at(*runs[j].scenario, *runs[j].controller, plan.duration, plan.times,
                    [&](size_t i, const MotionState& state) { kept[j][reached = i] = state; },
                    progress, interrupt, {insets[j]->observer()});
    // a run that ended early (diverged, stopped) stays where it ended
    for (size_t i = reached + 1; i < kept[j].size(); ++i) kept[j][i] = kept[j][reached];
    if (others) others->push_back(rj);
  }
  std::vector<const MotionState*> states(runs.size());
  std::vector<Overlay> overlays(runs.size());
  const auto frame = [&](size_t i, const MotionState& state) {
    for (int j = 0; j < count; ++j) {
      states[j] = j ? &kept[j][i] : &state;
      overlays[j] = pane_overlay(*runs[j].scenario, *runs[j].controller, *insets[j], *states[j],
                                 runs[j].label);
    }
    out.draw(plan.kinds[i], states, overlays);
  };
  RecordResult r;
  static_cast<RunResult&>(r) =
      simulate_at(*runs[0].scenario, *runs[0].controller, plan.duration, plan.times, frame,
                  progress, interrupt, {insets[0]->observer()});
  if (out.snapshot_missing()) {
    throw std::runtime_error("cannot write " + s.snapshot + ": the run " + to_string(r.status) +
                             " at t = " + fmt::format("{:g}", r.t_end) + " s, before the snapshot");
  }
  out.finish(s.video, r);
  r.trail.assign(out.trail().points().begin(), out.trail().points().end());
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  r.ms_per_frame = r.frames ? 1e3 * r.wall_seconds / static_cast<double>(r.frames) : 0;
  return r;
}

const CommandDoc& render_doc() {
  static const CommandDoc doc = [] {
    CommandDoc d{"render",
                 "off-screen H.264 MP4 (yuv420p) of a scenario's motion, and PNG snapshots",
                 scenario_argument_docs()};
    for (const ArgumentDoc& a : picture_argument_docs()) d.arguments.push_back(a);
    const std::vector<ArgumentDoc> more = {
        {"out", "the video file (.mp4)"},
        {"from", "time of the first frame [s]; the motion is simulated from 0"},
        {"fps", "frames per second of simulated time"},
        {"trail", "seconds of the toes' path drawn behind them (0: none)"},
        {"speed",
         "simulated seconds per second of video, a whole number (every speed-th frame "
         "of the fps clock)"},
        {"crf", "libx264's constant quality, 0 (lossless) to 51 (smallest file)"},
        {"snapshot", "also (or only) write one frame as a PNG"},
        {"snapshot_time", "time of the snapshot [s] (default: the first frame's)"},
        {"overlay", "the numbers in the top-left corner: on or off"},
        {"plots", "insets: a comma list of " + plot_names() +
                      ", or none; auto: those that apply to the controller"},
        {"compare",
         "another scenario, drawn on the right of this one: same camera, same clock, "
         "each labelled"},
        {"compare_set",
         "parameters that make the scenario on the right this one with other "
         "values (over the compared scenario's when both are given)"},
        {"style",
         "video: MuJoCo's 3-D picture; stick: a 2-D stick figure (links as lines, "
         "joints as dots, earlier instants fading behind)"},
        {"stick_instants",
         "a stick figure's earlier instants drawn behind the current one "
         "(0..64)"},
        {"stick_every", "the time between those instants [s], rounded to whole frames"}};
    d.arguments.insert(d.arguments.end(), more.begin(), more.end());
    return d;
  }();
  return doc;
}

}  // namespace gymsim
