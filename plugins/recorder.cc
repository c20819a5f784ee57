#include "plugins/recorder.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "plugins/atomic_file.h"
#include "plugins/png_file.h"

namespace gymsim {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Frames from the drawing thread to an encoder thread: a fixed pool of frame
// buffers cycling free -> drawn -> encoded -> free. The GL context stays on the
// drawing thread; the encoder thread only converts and encodes pixels.
class EncoderThread {
 public:
  EncoderThread(VideoEncoder& encoder, size_t frame_bytes, int depth) : encoder_(encoder) {
    buffers_.resize(static_cast<size_t>(depth));
    for (size_t i = 0; i < buffers_.size(); ++i) {
      buffers_[i].resize(frame_bytes);
      free_.push_back(i);
    }
    thread_ = std::thread([this] { run(); });
  }
  ~EncoderThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  EncoderThread(const EncoderThread&) = delete;
  EncoderThread& operator=(const EncoderThread&) = delete;

  // a free buffer to draw into (waits for the encoder); rethrows its error
  unsigned char* acquire() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !free_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    current_ = free_.front();
    free_.pop_front();
    return buffers_[current_].data();
  }
  // the buffer last acquired is ready for the encoder
  void submit() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      drawn_.push_back(current_);
    }
    changed_.notify_all();
  }
  // waits until every submitted frame is encoded; rethrows the encoder's error
  void drain() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return (drawn_.empty() && !busy_) || error_; });
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [this] { return !drawn_.empty() || stop_; });
      if (drawn_.empty()) return;  // stopped with nothing left
      const size_t i = drawn_.front();
      drawn_.pop_front();
      busy_ = true;
      lock.unlock();
      std::exception_ptr error;
      try {
        encoder_.add_frame(buffers_[i].data());
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      busy_ = false;
      free_.push_back(i);
      if (error) {
        error_ = error;
        changed_.notify_all();
        return;
      }
      changed_.notify_all();
    }
  }

  VideoEncoder& encoder_;
  std::vector<std::vector<unsigned char>> buffers_;
  std::deque<size_t> free_, drawn_;
  size_t current_ = 0;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

void copy_step_state(const MotionStep& step, bool end, MotionState& out) {
  out.t = end ? step.t1 : step.t0;
  out.qpos = end ? step.qpos1 : step.qpos0;
  out.qvel = end ? step.qvel1 : step.qvel0;
  out.revolutions = end ? step.revolutions1 : step.revolutions0;
}

}  // namespace

// ---------------------------------------------------------------- the loop

RunResult simulate_steps(const Scenario& scenario, Controller& controller, double duration,
                         const std::function<void(const MotionStep&)>& on_step,
                         const Progress& progress) {
  // a sink that watches the steps and keeps nothing else
  class StepSink final : public RunSink {
   public:
    explicit StepSink(const std::function<void(const MotionStep&)>& f) : f_(f) {}
    void sample(double, const Eigen::VectorXd&, const Eigen::VectorXd&, const Eigen::VectorXd&,
                long) override {}
    void section(const SectionRecord&) override {}
    bool wants_steps() const override { return true; }
    void step(const MotionStep& step) override { f_(step); }

   private:
    const std::function<void(const MotionStep&)>& f_;
  } sink(on_step);
  ClosedLoopSettings settings = ClosedLoopSettings::from(scenario);  // run.converge_tol
  settings.duration = duration;
  settings.log_dt = duration;  // no trajectory samples are kept
  return run_closed_loop(scenario.model.get(), scenario.section(), scenario.initial_qpos(),
                         scenario.initial_qvel(), controller, settings, sink, progress);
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
    sim_.set_ctrl(step.u);
    if (sim_.step(t) == StepStatus::diverged) throw std::runtime_error(sim_.divergence());
    out.t = t;
    out.qpos = sim_.qpos();
    out.qvel = sim_.qvel();
    out.revolutions = step.revolutions0;
  }
  out.u = step.u;
  // the crossing at t1 belongs to the state at t1 only
  out.sections = step.sections - (step.crossed && t < step.t1 ? 1 : 0);
  out.active = step.active;
  out.last_hold = step.last_hold;
  out.last_hold_t = step.last_hold_t;
}

RunResult simulate_at(const Scenario& scenario, Controller& controller, double duration,
                      const std::vector<double>& times,
                      const std::function<void(size_t, const MotionState&)>& at,
                      const Progress& progress) {
  for (size_t i = 0; i < times.size(); ++i) {
    if (!(times[i] >= 0 && times[i] <= duration) || (i && times[i] < times[i - 1]))
      throw std::invalid_argument("simulate_at: times must ascend within [0, duration]");
  }
  StepInterpolant interpolant(scenario);
  MotionState state;
  size_t next = 0;
  // times at the start
  for (; next < times.size() && times[next] <= 0; ++next) {
    state.t = 0;
    state.qpos = scenario.initial_qpos();
    state.qvel = scenario.initial_qvel();
    state.u = Eigen::VectorXd::Zero(scenario.model->nu);
    at(next, state);
  }
  return simulate_steps(
      scenario, controller, duration,
      [&](const MotionStep& step) {
        for (; next < times.size() && times[next] <= step.t1; ++next) {
          interpolant.state_at(step, times[next], state);
          at(next, state);
        }
      },
      progress);
}

std::vector<double> frame_times(double from, double duration, int fps) {
  if (fps <= 0) throw std::invalid_argument("--fps must be positive");
  const double eps = 1e-9;  // k / fps within a nanosecond of a bound counts as on it
  const long k0 = static_cast<long>(std::ceil(from * fps - eps));
  const long k1 = static_cast<long>(std::ceil(duration * fps - eps));
  std::vector<double> t;
  for (long k = std::max(0L, k0); k < k1; ++k) t.push_back(static_cast<double>(k) / fps);
  return t;
}

// ---------------------------------------------------------------- pictures

Overlay overlay_text(const mjModel* m, const std::string& controller, const MotionState& s,
                     int width) {
  const bool compact = width < 640;
  Overlay o;
  auto line = [&](const std::string& name, const std::string& value) {
    if (!o.names.empty()) {
      o.names += '\n';
      o.values += '\n';
    }
    o.names += name;
    o.values += value;
  };
  const std::string control = controller == "none"
                                  ? std::string(compact ? "free" : "none (free motion)")
                                  : controller + (s.active ? ": active" : ": idle");
  std::string torques;
  for (int i = 0; i < m->nu; ++i) {
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, i);
    torques += fmt::format("{}{} {:+.4g}", i ? "  " : "", name ? name : fmt::format("u{}", i + 2),
                           i < s.u.size() ? s.u[i] : 0.0);
  }
  if (compact) {  // one column: mjr_overlay draws `names` alone
    line(fmt::format("t {:.2f} s  rev {}", s.t, s.revolutions), "");
    line(control, "");
    if (m->nu) line(torques, "");
    o.values.clear();
    return o;
  }
  line("time", fmt::format("{:.3f} s", s.t));
  line("revolutions", fmt::format("{}", s.revolutions));
  line("control", control);
  if (m->nu) line("torque [N m]", torques);
  if (s.last_hold.size()) {
    std::string pulse;
    for (Eigen::Index i = 0; i < s.last_hold.size(); ++i)
      pulse += fmt::format("{}{:+.3g}", i ? ", " : "", s.last_hold[i]);
    line("last pulse", fmt::format("{} at {:.2f} s", pulse, s.last_hold_t));
  }
  return o;
}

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
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("--duration must be positive");
  if (!(from >= 0) || !(from < duration))
    throw std::invalid_argument("--from must be in [0, duration)");
  if (fps <= 0 || fps > 1000) throw std::invalid_argument("--fps must be in [1, 1000]");
  if (video.empty() && snapshot.empty())
    throw std::invalid_argument("nothing to write: give -o FILE.mp4 and/or --snapshot FILE.png");
  if (!snapshot.empty() && !std::isnan(snapshot_time) &&
      !(snapshot_time >= 0 && (video.empty() || snapshot_time < duration)))
    throw std::invalid_argument("--snapshot-time must be in [0, duration)");
  if (queue < 0 || queue > 64) throw std::invalid_argument("queue must be in [0, 64]");
  if (!video.empty()) check_video_path(video);
}

RecordResult record(const Scenario& scenario, Controller& controller, const RecordSettings& s,
                    const Progress& progress) {
  const auto wall_start = Clock::now();
  s.validate();
  const mjModel* m = scenario.model.get();
  s.render.validate(m);
  EncoderSettings es = s.encoder;
  es.width = s.render.width;
  es.height = s.render.height;
  es.fps = s.fps;
  es.validate();

  // the outputs first: a bad path fails before any simulation
  std::unique_ptr<VideoEncoder> encoder;
  if (!s.video.empty()) encoder = std::make_unique<VideoEncoder>(s.video, es);
  std::unique_ptr<AtomicFile> snapshot_file;
  if (!s.snapshot.empty()) snapshot_file = std::make_unique<AtomicFile>(s.snapshot);

  // the video's renderer (fast settings); the snapshot's, a still, at full quality
  std::unique_ptr<OffscreenRenderer> video, still;
  std::unique_ptr<EncoderThread> pipe;
  std::vector<unsigned char> pixels;
  if (encoder) {
    video = std::make_unique<OffscreenRenderer>(m, scenario.chain, s.render);
    pixels.resize(video->frame_bytes());
    if (s.queue > 0)
      pipe = std::make_unique<EncoderThread>(*encoder, video->frame_bytes(), s.queue);
  }
  if (snapshot_file) {
    RenderSettings quality;
    quality.width = s.render.width;
    quality.height = s.render.height;
    still = std::make_unique<OffscreenRenderer>(m, scenario.chain, quality);
  }

  // the frame times, and the snapshot's among them
  enum : unsigned char { kFrame = 1, kSnapshot = 2 };
  std::vector<double> times;
  if (encoder) times = frame_times(s.from, s.duration, s.fps);
  std::vector<unsigned char> kinds(times.size(), kFrame);
  const double snapshot_time = std::isnan(s.snapshot_time) ? s.from : s.snapshot_time;
  if (snapshot_file) {
    const auto it = std::lower_bound(times.begin(), times.end(), snapshot_time);
    const auto at = kinds.begin() + (it - times.begin());
    if (it != times.end() && *it == snapshot_time) {
      *at |= kSnapshot;
    } else {
      kinds.insert(at, kSnapshot);
      times.insert(it, snapshot_time);
    }
  }
  const double duration = encoder ? s.duration : snapshot_time;
  const std::string controller_name = scenario.params.text("controller");

  RecordResult r;
  static_cast<RunResult&>(r) = simulate_at(
      scenario, controller, duration, times,
      [&](size_t i, const MotionState& state) {
        const Overlay overlay = overlay_text(m, controller_name, state, s.render.width);
        if (kinds[i] & kSnapshot) {
          std::vector<unsigned char> rgb(still->frame_bytes());
          still->draw(state.qpos, overlay);
          still->read(rgb.data());
          write_png(*snapshot_file, still->width(), still->height(), rgb.data());
        }
        if (!(kinds[i] & kFrame)) return;
        video->draw(state.qpos, overlay);
        if (pipe) {
          video->read(pipe->acquire());
          pipe->submit();
        } else {
          video->read(pixels.data());
          encoder->add_frame(pixels.data());
        }
      },
      progress);
  if (snapshot_file && snapshot_file->get()) {
    throw std::runtime_error("cannot write " + s.snapshot + ": the run " + r.status +
                             " at t = " + fmt::format("{:g}", r.t_end) + " s, before the snapshot");
  }
  if (encoder) {
    if (pipe) pipe->drain();
    pipe.reset();
    encoder->finish();
    r.frames = encoder->frames();
    r.encoder = encoder->encoder_name();
    std::error_code ec;
    r.bytes = static_cast<long long>(std::filesystem::file_size(s.video, ec));
  }
  r.wall_seconds = seconds_since(wall_start);
  r.ms_per_frame = r.frames ? 1e3 * r.wall_seconds / static_cast<double>(r.frames) : 0;
  return r;
}

void StickSettings::validate() const {
  if (!(duration > 0) || !std::isfinite(duration))
    throw std::invalid_argument("--duration must be positive");
  if (instants < 2 || instants > 64) throw std::invalid_argument("--instants must be in [2, 64]");
  if (!(thin > 0 && thin <= 1)) throw std::invalid_argument("thin must be in (0, 1]");
  if (path.empty()) throw std::invalid_argument("stick: no output file (-o FILE.png)");
}

StickResult draw_stick(const Scenario& scenario, Controller& controller, const StickSettings& s,
                       const Progress& progress) {
  s.validate();
  const mjModel* m = scenario.model.get();
  s.render.validate(m);
  AtomicFile file(s.path);  // a bad path fails before the simulation
  OffscreenRenderer renderer(m, scenario.chain, s.render);

  // the steps since the last crossing, and those of the revolution before it
  std::vector<MotionStep> current, last;
  bool from_crossing = false;  // `current` starts on a crossing
  StickResult r;
  static_cast<RunResult&>(r) = simulate_steps(
      scenario, controller, s.duration,
      [&](const MotionStep& step) {
        current.push_back(step);
        if (!step.crossed) return;
        if (from_crossing) std::swap(last, current);
        current.clear();
        from_crossing = true;
      },
      progress);
  if (last.empty()) {
    throw std::runtime_error(fmt::format(
        "no full revolution between two section crossings in {} s ({} crossings): try a longer "
        "--duration",
        s.duration, r.sections));
  }
  r.t_from = last.front().t0;
  r.t_to = last.back().t1;
  r.instants = s.instants;

  StepInterpolant interpolant(scenario);
  MotionState state;
  std::vector<Eigen::VectorXd> poses;
  size_t k = 0;
  for (int i = 0; i < s.instants; ++i) {
    const double t = r.t_from + (r.t_to - r.t_from) * i / s.instants;
    while (k + 1 < last.size() && last[k].t1 < t) ++k;
    interpolant.state_at(last[k], std::clamp(t, last[k].t0, last[k].t1), state);
    poses.push_back(state.qpos);
  }
  renderer.draw_poses(poses, s.thin);
  std::vector<unsigned char> pixels(renderer.frame_bytes());
  renderer.read(pixels.data());
  write_png(file, renderer.width(), renderer.height(), pixels.data());
  return r;
}

}  // namespace gymsim
