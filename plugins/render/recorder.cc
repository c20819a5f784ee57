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
#include "plugins/render/motion_sampler.h"
#include "plugins/render/overlay.h"
#include "plugins/render/png_file.h"
#include "plugins/render/stick_figure.h"

namespace gymsim {
namespace {

using Clock = std::chrono::steady_clock;

// The times to draw: the video's frames and the snapshot's time among them (and, in the stick
// style, the earlier instants those pictures show, kept but not drawn: kind 0).
struct FramePlan {
  enum : unsigned char { kFrame = 1, kSnapshot = 2 };
  std::vector<double> times;
  std::vector<unsigned char> kinds;  // kFrame, kSnapshot, both, or 0, per time
  double duration = 0;               // simulated up to here [s]
};

FramePlan plan_frames(const RecordSettings& s) {
  FramePlan p;
  if (!s.video.empty()) p.times = frame_times(s.from, s.duration, s.fps);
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

// The outputs, opened before any simulation (a bad path fails first): the video's encoder and
// renderer (fast settings) with its encoder thread, and the snapshot's file and renderer (a
// still, at full quality); in the stick style one stick figure draws both.
class Outputs {
 public:
  Outputs(const Scenario& scenario, const RecordSettings& s)
      : width_(s.render.width), height_(s.render.height) {
    const mjModel* m = scenario.model.get();
    if (!s.video.empty()) encoder_ = std::make_unique<VideoEncoder>(s.video, s.video_encoder());
    if (!s.snapshot.empty()) snapshot_ = std::make_unique<AtomicFile>(s.snapshot);
    if (s.style == "stick") {
      stick_ = std::make_unique<StickFigure>(m, scenario.chain, s.render, s.stick_trail());
    }
    if (encoder_) {
      if (!stick_) video_ = std::make_unique<OffscreenRenderer>(m, scenario.chain, s.render);
      pixels_.resize(frame_bytes());
      if (s.queue > 0) pipe_ = std::make_unique<EncoderThread>(*encoder_, frame_bytes(), s.queue);
    }
    if (snapshot_ && !stick_) {
      RenderSettings quality;
      quality.width = s.render.width;
      quality.height = s.render.height;
      still_ = std::make_unique<OffscreenRenderer>(m, scenario.chain, quality);
    }
  }

  void draw(unsigned char kind, const MotionState& state, const Overlay& overlay) {
    if (stick_) stick_->remember(state.t, state.qpos);
    if (kind & FramePlan::kSnapshot) {
      std::vector<unsigned char> rgb(frame_bytes());
      picture(still_.get(), state, overlay);
      read(still_.get(), rgb.data());
      write_png(*snapshot_, width_, height_, rgb.data());
    }
    if (!(kind & FramePlan::kFrame)) return;
    picture(video_.get(), state, overlay);
    if (pipe_) {
      read(video_.get(), pipe_->acquire());
      pipe_->submit();
    } else {
      read(video_.get(), pixels_.data());
      encoder_->add_frame(pixels_.data());
    }
  }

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
  std::unique_ptr<VideoEncoder> encoder_;
  std::unique_ptr<AtomicFile> snapshot_;
  std::unique_ptr<OffscreenRenderer> video_, still_;
  std::unique_ptr<EncoderThread> pipe_;
  std::vector<unsigned char> pixels_;
  std::unique_ptr<StickFigure> stick_;  // the stick style's pictures (no renderer then)
  int width_, height_;

  size_t frame_bytes() const { return static_cast<size_t>(3) * width_ * height_; }
  // draws the state with the renderer, or as the stick figure in that style
  void picture(OffscreenRenderer* renderer, const MotionState& state, const Overlay& overlay) {
    if (stick_) {
      stick_->draw(state.t, state.qpos);
    } else {
      renderer->draw(state.qpos, overlay);
    }
  }
  void read(OffscreenRenderer* renderer, unsigned char* rgb) {
    if (stick_) {
      stick_->read(rgb);
    } else {
      renderer->read(rgb);
    }
  }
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
    throw std::invalid_argument(
        "nothing to write: give `video` FILE.mp4 and/or `snapshot` FILE.png");
  if (snapshot.empty() && !std::isnan(snapshot_time))
    throw FieldError("snapshot_time", "needs `snapshot` FILE.png");
  if (!snapshot.empty() && !std::isnan(snapshot_time) &&
      !(snapshot_time >= 0 && (video.empty() || snapshot_time < duration)))
    throw FieldError("snapshot_time", "must be in [0, duration)");
  if (queue < 0 || queue > 64) throw FieldError("queue", "must be in [0, 64]");
  if (style != "video" && style != "stick")
    throw FieldError("style", "'" + style + "': must be video or stick");
  if (stick_instants < 0 || stick_instants > 64)
    throw FieldError("stick_instants", "must be in [0, 64]");
  if (!(stick_every > 0 && stick_every <= 10))
    throw FieldError("stick_every", "must be in (0, 10] s");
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
  StickTrail trail;
  trail.instants = stick_instants;
  trail.fps = fps;
  trail.stride = static_cast<int>(std::max(1L, std::lround(stick_every * fps)));
  return trail;
}

EncoderSettings RecordSettings::video_encoder() const {
  EncoderSettings es = encoder;
  es.width = render.width;
  es.height = render.height;
  es.fps = fps;
  return es;
}

RecordResult record(const Scenario& scenario, Controller& controller, const RecordSettings& s,
                    const Progress& progress, const Interrupt& interrupt) {
  const auto wall_start = Clock::now();
  s.validate();
  const mjModel* m = scenario.model.get();
  s.validate_picture(m);
  Outputs out(scenario, s);
  FramePlan plan = plan_frames(s);
  if (s.style == "stick") add_trail_times(s.stick_trail(), plan);
  const ControllerKind kind = scenario.controller();

  RecordResult r;
  static_cast<RunResult&>(r) = simulate_at(
      scenario, controller, plan.duration, plan.times,
      [&](size_t i, const MotionState& state) {
        out.draw(plan.kinds[i], state, overlay_text(m, kind, state, s.render.width));
      },
      progress, interrupt);
  if (out.snapshot_missing()) {
    throw std::runtime_error("cannot write " + s.snapshot + ": the run " + to_string(r.status) +
                             " at t = " + fmt::format("{:g}", r.t_end) + " s, before the snapshot");
  }
  out.finish(s.video, r);
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  r.ms_per_frame = r.frames ? 1e3 * r.wall_seconds / static_cast<double>(r.frames) : 0;
  return r;
}

}  // namespace gymsim
