// bench_render: the render speed of the shipped recorder against a naive loop (--help lists
// the options).
//
// Renders the same motion (default: 10 s of models/scenarios/free-grm1-case1.xml
// at 1280x720, 60 fps) twice in one process and prints the wall times as JSON:
//   naive    one thread: update scene, render, read pixels (RGB), convert them with
//            libswscale and encode, in turn, with MuJoCo's default picture (4x
//            multisampling, 28 facets) and libx264's default preset (medium)
//   shipped  gymsim's recorder (plugins/render/recorder.h): encoding on its own thread
//            behind a queue of frames, no multisampling, 16 facets, pixels read as the
//            buffer holds them (RGBA) and converted by libyuv, libx264 veryfast/animation
//   stick    the shipped recorder in the stick style (--style stick: a 2-D stick figure drawn
//            on the CPU, 8 earlier instants), with its ratio to the 3-D video per frame, and
//            the stick figure's drawing alone (draw and read a frame, no encoding)
// --variants adds the two halves (threading alone, settings alone) to say
// where the gain comes from; --plots the shipped recorder's insets (default: the controller's,
// "none" for the picture without them); --no-stick leaves the stick style out. Not a test: the
// numbers depend on the machine.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "plugins/render/motion_sampler.h"
#include "plugins/render/overlay.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_figure.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"

namespace {

using namespace gymsim;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// CPU time of the whole process, all threads (llvmpipe's and x264's included) [s]
double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

long long file_bytes(const std::string& path) {
  std::error_code ec;
  return static_cast<long long>(std::filesystem::file_size(path, ec));
}

// the naive loop, written out: every stage in turn on one thread
nlohmann::json naive(const Scenario& scenario, double duration, int fps, int width, int height,
                     const std::string& path) {
  const auto start = Clock::now();
  const double cpu0 = cpu_seconds();
  RenderSettings rs;  // MuJoCo's defaults
  rs.width = width;
  rs.height = height;
  EncoderSettings es;  // libx264's defaults, FFmpeg's own converter
  es.converter = "swscale";
  es.width = width;
  es.height = height;
  es.fps = fps;
  Controller controller = make_controller(scenario);
  VideoEncoder encoder(path, es);
  OffscreenRenderer renderer(scenario.model.get(), scenario.chain, rs);
  std::vector<unsigned char> rgb(renderer.frame_bytes());
  double draw = 0, read = 0, encode = 0;
  simulate_at(scenario, controller, duration, frame_times(0, duration, fps),
              [&](size_t, const MotionState& s) {
                auto t = Clock::now();
                renderer.draw(s.qpos, overlay_text(scenario.model.get(), controller, s));
                draw += since(t);
                t = Clock::now();
                renderer.read(rgb.data());
                read += since(t);
                t = Clock::now();
                encoder.add_frame(rgb.data());
                encode += since(t);
              });
  auto t = Clock::now();
  encoder.finish();
  encode += since(t);
  const double wall = since(start);
  const double frames = static_cast<double>(encoder.frames());
  return {{"wall_seconds", wall},
          {"cpu_seconds", cpu_seconds() - cpu0},
          {"frames", encoder.frames()},
          {"ms_per_frame", 1e3 * wall / frames},
          {"ms_draw", 1e3 * draw / frames},
          {"ms_read", 1e3 * read / frames},
          {"ms_encode", 1e3 * encode / frames},
          {"bytes", file_bytes(path)}};
}

nlohmann::json shipped(const Scenario& scenario, const RecordSettings& s) {
  const double cpu0 = cpu_seconds();
  Controller controller = make_controller(scenario);
  const RecordResult r = record(scenario, controller, s);
  return {{"wall_seconds", r.wall_seconds},
          {"cpu_seconds", cpu_seconds() - cpu0},
          {"frames", r.frames},
          {"ms_per_frame", r.ms_per_frame},
          {"bytes", r.bytes}};
}

// the stick figure's own cost per frame: remember, draw and read, without encoding [ms]
double stick_draw_ms(const Scenario& scenario, const RecordSettings& s) {
  StickFigure figure(scenario.model.get(), scenario.chain, s.render, s.stick_trail());
  std::vector<unsigned char> rgb(figure.frame_bytes());
  Controller controller = make_controller(scenario);
  double seconds = 0;
  const std::vector<double> times = frame_times(0, s.duration, s.fps);
  simulate_at(scenario, controller, s.duration, times, [&](size_t, const MotionState& m) {
    const auto t = Clock::now();
    figure.remember(m.t, m.qpos);
    figure.draw(m.t, m.qpos);
    figure.read(rgb.data());
    seconds += since(t);
  });
  return 1e3 * seconds / static_cast<double>(times.size());
}

// the command line: the motion, the picture, and knobs for exploring the shipped settings
struct Options {
  std::string scenario = std::string(GYMSIM_MODELS_DIR) + "/scenarios/free-grm1-case1.xml";
  std::string out = std::filesystem::temp_directory_path() / "gymsim_bench_render";
  double duration = 10;
  int fps = 60, width = 1280, height = 720;
  bool variants = false, naive = true, stick = true;
  int samples = -1, slices = -1, x264_threads = -1, queue = -1;
  std::string preset, tune = "-", plots;
};

// the options into `o`; `size` is parsed after the command line is
void add_options(CLI::App& app, Options& o, std::string& size) {
  app.add_option("scenario", o.scenario, "the scenario rendered")->capture_default_str();
  app.add_option("--duration", o.duration, "simulated time [s]")->capture_default_str();
  app.add_option("--fps", o.fps, "frames per second")->capture_default_str();
  app.add_option("--size", size, "picture size WxH [pixels]")->capture_default_str();
  app.add_option("--out", o.out, "folder for the videos")->capture_default_str();
  app.add_option("--samples", o.samples, "the shipped recorder's multisamples (-1: its own)");
  app.add_option("--slices", o.slices, "its facets around capsules (-1: its own)");
  app.add_option("--preset", o.preset, "its libx264 preset (empty: its own)");
  app.add_option("--tune", o.tune, "its libx264 tuning (-: its own)");
  app.add_option("--x264-threads", o.x264_threads, "its encoder threads (-1 or 0: its own)");
  app.add_option("--queue", o.queue, "its frames between drawing and encoding (-1: its own)");
  app.add_option("--plots", o.plots, "its insets (empty: the controller's)");
  app.add_flag("!--no-naive", o.naive, "leave the naive loop out");
  app.add_flag("!--no-stick", o.stick, "leave the stick style out");
  app.add_flag("--variants", o.variants, "also the two halves: threading alone, settings alone");
}

// the shipped recorder's settings, with the knobs given
RecordSettings shipped_settings(const Options& o) {
  RecordSettings s;
  s.duration = o.duration;
  s.fps = o.fps;
  s.render.width = o.width;
  s.render.height = o.height;
  s.video = o.out + "/shipped.mp4";
  if (o.samples >= 0) s.render.samples = o.samples;
  if (o.slices >= 0) s.render.slices = o.slices;
  if (!o.preset.empty()) s.encoder.preset = o.preset;
  if (o.tune != "-") s.encoder.tune = o.tune;
  if (o.x264_threads >= 0) s.encoder.threads = o.x264_threads;
  if (o.queue >= 0) s.queue = o.queue;
  if (!o.plots.empty()) s.plots = o.plots;
  return s;
}

// the two halves: threading alone (MuJoCo's and libx264's defaults), settings alone
void variants(const Scenario& scenario, const Options& o, const RecordSettings& s,
              nlohmann::json& j) {
  RecordSettings threaded = s;
  threaded.render = RenderSettings{};
  threaded.render.width = o.width;
  threaded.render.height = o.height;
  threaded.encoder = EncoderSettings{};
  threaded.video = o.out + "/threaded-defaults.mp4";
  std::fprintf(stderr, "bench_render: default settings with the encoder thread...\n");
  j["threaded_default_settings"] = shipped(scenario, threaded);
  RecordSettings one = s;
  one.queue = 0;
  one.video = o.out + "/one-thread-fast.mp4";
  std::fprintf(stderr, "bench_render: fast settings on one thread...\n");
  j["one_thread_fast_settings"] = shipped(scenario, one);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_render: the shipped recorder against a naive render loop, timed in one run"};
  Options o;
  std::string size = fmt::format("{}x{}", o.width, o.height);
  add_options(app, o, size);
  CLI11_PARSE(app, argc, argv);
  try {
    if (std::sscanf(size.c_str(), "%dx%d", &o.width, &o.height) != 2)
      throw std::invalid_argument("--size '" + size + "': expected WxH");
    std::filesystem::create_directories(o.out);
    const Scenario scenario = load_scenario(o.scenario);
    std::fprintf(stderr, "bench_render: %s, %g s at %d fps, %dx%d, files in %s\n",
                 o.scenario.c_str(), o.duration, o.fps, o.width, o.height, o.out.c_str());
    const RecordSettings s = shipped_settings(o);
    nlohmann::json j;
    j["scenario"] = scenario.name;
    j["duration"] = o.duration;
    j["fps"] = o.fps;
    j["size"] = {o.width, o.height};
    j["threads"] = std::thread::hardware_concurrency();
    j["shipped_settings"] = {{"samples", s.render.samples},
                             {"slices", s.render.slices},
                             {"preset", s.encoder.preset},
                             {"tune", s.encoder.tune},
                             {"x264_threads", s.video_encoder().threads},
                             {"queue", s.queue},
                             {"plots", s.plots}};
    if (o.naive) {
      std::fprintf(stderr, "bench_render: naive loop...\n");
      j["naive"] = naive(scenario, o.duration, o.fps, o.width, o.height, o.out + "/naive.mp4");
    }
    std::fprintf(stderr, "bench_render: shipped recorder...\n");
    j["shipped"] = shipped(scenario, s);
    if (o.stick) {
      std::fprintf(stderr, "bench_render: shipped recorder, stick style...\n");
      RecordSettings stick = s;
      stick.style = "stick";
      stick.video = o.out + "/stick.mp4";
      j["stick"] = shipped(scenario, stick);
      j["stick"]["ms_draw"] = stick_draw_ms(scenario, stick);
      j["stick_over_video_per_frame"] =
          j["stick"]["ms_per_frame"].get<double>() / j["shipped"]["ms_per_frame"].get<double>();
    }
    if (o.variants) variants(scenario, o, s, j);
    if (o.naive)
      j["ratio"] =
          j["naive"]["wall_seconds"].get<double>() / j["shipped"]["wall_seconds"].get<double>();
    std::cout << j.dump(2) << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
}
