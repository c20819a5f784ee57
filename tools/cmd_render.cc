// gymsim render SCENARIO.xml -o FILE.mp4 [--duration S] [--from S] [--fps N] [--size WxH]
//     [--snapshot FILE.png] [--snapshot-time S] [--set K=V]...
// gymsim stick SCENARIO.xml -o FILE.png [--duration S] [--instants N] [--size WxH] [--set K=V]...
#include <fmt/format.h>

#include <cstdio>
#include <iostream>
#include <optional>
#include <regex>

#include "plugins/atomic_file.h"
#include "plugins/recorder.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

// "WxH" => (W, H); the sizes themselves are checked by RenderSettings
void parse_size(const std::string& text, RenderSettings& r) {
  static const std::regex form(R"(\s*(-?\d+)\s*[xX]\s*(-?\d+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw std::invalid_argument("--size '" + text + "': expected WxH, e.g. 1280x720");
  try {
    r.width = std::stoi(m[1]);
    r.height = std::stoi(m[2]);
  } catch (const std::out_of_range&) {
    throw std::invalid_argument("--size '" + text + "': out of range");
  }
}

Progress progress_for(const char* what) {
  return [what](double t, double duration, long sections) {
    progress_line(fmt::format("{}: t = {:.1f} / {:.1f} s ({:.0f}%), {} sections", what, t, duration,
                              100 * t / duration, sections));
  };
}

void add_common(CLI::App* c, std::string& scenario, std::vector<std::string>& sets,
                std::optional<double>& duration, std::string& size) {
  c->add_option("scenario", scenario, "scenario (or robot) MJCF file")->required();
  c->add_option("--duration", duration, "simulated time from t = 0 [s] (run.duration)");
  c->add_option("--size", size,
                "picture size WxH [pixels], at most the model's offwidth x offheight");
  c->add_option("--set", sets, "override a parameter, name=value (repeatable)");
}

}  // namespace

Command add_render(CLI::App& app) {
  struct Args {
    std::string scenario, out, snapshot, size = "1280x720";
    std::vector<std::string> sets;
    std::optional<double> duration, snapshot_time;
    double from = 0;
    int fps = 60;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "render", "off-screen H.264 MP4 (yuv420p) of a scenario's motion, and PNG snapshots");
  add_common(c, args->scenario, args->sets, args->duration, args->size);
  c->add_option("-o,--out", args->out, "the video file (.mp4)");
  c->add_option("--fps", args->fps, "frames per second of simulated time (default 60)");
  c->add_option("--from", args->from,
                "time of the first frame [s]; the motion is simulated from 0 (default 0)");
  c->add_option("--snapshot", args->snapshot, "also (or only) write one frame as a PNG");
  c->add_option("--snapshot-time", args->snapshot_time,
                "time of the snapshot [s] (default --from)");
  return [args] {
    RecordSettings s;
    parse_size(args->size, s.render);
    if (args->fps <= 0) throw std::invalid_argument("--fps must be positive");
    std::vector<std::string> sets = args->sets;
    if (args->duration) sets.push_back(fmt::format("run.duration={}", *args->duration));
    const Scenario scenario = load_scenario(args->scenario, sets);
    s.duration = scenario.params.number("run.duration");
    s.from = args->from;
    s.fps = args->fps;
    s.video = args->out;
    s.snapshot = args->snapshot;
    if (args->snapshot_time) s.snapshot_time = *args->snapshot_time;
    s.validate();
    s.render.validate(scenario.model.get());
    // a bad path says so before anything else (the probe leaves no file)
    for (const std::string& path : {s.video, s.snapshot}) {
      if (!path.empty()) AtomicFile probe(path);
    }
    // the controller's design (which may refuse) comes before any output
    std::unique_ptr<Controller> controller = make_controller(scenario);
    std::fprintf(stderr, "render: %s, controller %s, t = %g..%g s at %d fps, %dx%d%s%s\n",
                 scenario.path.c_str(), scenario.params.text("controller").c_str(), s.from,
                 s.duration, s.fps, s.render.width, s.render.height,
                 s.video.empty() ? "" : (", video " + s.video).c_str(),
                 s.snapshot.empty() ? "" : (", snapshot " + s.snapshot).c_str());
    const RecordResult r = record(scenario, *controller, s, progress_for("render"));
    progress_done();
    nlohmann::json j = summary_json(scenario, r);  // the run's keys, as gymsim run has them
    j["size"] = {s.render.width, s.render.height};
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
    std::cout << j.dump(2) << std::endl;
    if (r.status != "ok") {
      std::fprintf(stderr, "gymsim: render: the run %s: %s\n", r.status.c_str(), r.message.c_str());
      return 3;
    }
    return 0;
  };
}

Command add_stick(CLI::App& app) {
  struct Args {
    std::string scenario, out, size = "1280x720";
    std::vector<std::string> sets;
    std::optional<double> duration;
    int instants = 16;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "stick", "PNG stick diagram: the chain at evenly spaced instants of the last revolution");
  add_common(c, args->scenario, args->sets, args->duration, args->size);
  c->add_option("-o,--out", args->out, "the picture (.png)")->required();
  c->add_option("--instants", args->instants, "poses drawn over the revolution (default 16)");
  return [args] {
    StickSettings s;
    parse_size(args->size, s.render);
    std::vector<std::string> sets = args->sets;
    if (args->duration) sets.push_back(fmt::format("run.duration={}", *args->duration));
    const Scenario scenario = load_scenario(args->scenario, sets);
    s.duration = scenario.params.number("run.duration");
    s.instants = args->instants;
    s.path = args->out;
    s.validate();
    s.render.validate(scenario.model.get());
    { AtomicFile probe(s.path); }  // a bad path says so first (the probe leaves no file)
    std::unique_ptr<Controller> controller = make_controller(scenario);
    std::fprintf(stderr, "stick: %s, controller %s, %g s, %d instants, %dx%d, out %s\n",
                 scenario.path.c_str(), scenario.params.text("controller").c_str(), s.duration,
                 s.instants, s.render.width, s.render.height, s.path.c_str());
    const StickResult r = draw_stick(scenario, *controller, s, progress_for("stick"));
    progress_done();
    nlohmann::json j = summary_json(scenario, r);
    j["picture"] = s.path;
    j["size"] = {s.render.width, s.render.height};
    j["revolution"] = {r.t_from, r.t_to};
    j["period"] = r.t_to - r.t_from;
    j["instants"] = r.instants;
    std::cout << j.dump(2) << std::endl;
    return 0;
  };
}

}  // namespace gymsim::tools
