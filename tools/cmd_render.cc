// gymsim render SCENARIO.xml -o FILE.mp4 [--duration S] [--from S] [--fps N] [--size WxH]
//     [--snapshot FILE.png] [--snapshot-time S] [--style video|stick] [--stick-instants N]
//     [--stick-every S] [--set K=V]...
// gymsim stick SCENARIO.xml -o FILE.png [--duration S] [--instants N] [--size WxH] [--set K=V]...
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <regex>

#include "plugins/base/exit_status.h"
#include "plugins/base/field_error.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_diagram.h"
#include "plugins/scenario/controller_factory.h"
#include "plugins/scenario/scenario_run.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

// --size WxH, its default the picture's own; the sizes themselves are checked by RenderSettings
void add_size(CLI::App* c, std::string& size, const RenderSettings& defaults,
              const std::string& more = "") {
  size = fmt::format("{}x{}", defaults.width, defaults.height);
  const std::string text =
      "picture size WxH [pixels], at most the model's offwidth x offheight (even for a video" +
      more + ")";
  c->add_option("--size", size, text)->capture_default_str();
}

void parse_size(const std::string& text, RenderSettings& r) {
  static const std::regex form(R"(\s*(-?\d+)\s*[xX]\s*(-?\d+)\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw FieldError("size", "'" + text + "': expected WxH, e.g. 1280x720");
  try {
    r.width = std::stoi(m[1]);
    r.height = std::stoi(m[2]);
  } catch (const std::out_of_range&) {
    throw FieldError("size", "'" + text + "': out of range");
  }
}

// --style and the stick figure's trail
void add_style(CLI::App* c, RecordSettings& o) {
  c->add_option("--style", o.style,
                "video: MuJoCo's 3-D picture; stick: a 2-D stick figure (links as lines, joints "
                "as dots, earlier instants fading behind)")
      ->capture_default_str();
  c->add_option("--stick-instants", o.stick_instants,
                "--style stick: earlier instants drawn behind the current one (0..64)")
      ->capture_default_str();
  c->add_option("--stick-every", o.stick_every,
                "--style stick: time between those instants [s], rounded to whole frames")
      ->capture_default_str();
}

}  // namespace

Command add_render(CLI::App& app) {
  struct Args {
    ScenarioArgs scenario;
    RecordSettings settings;
    std::string size;
    std::optional<double> snapshot_time;
  };
  auto args = std::make_shared<Args>();
  RecordSettings& o = args->settings;  // the options fill it, over its defaults
  CLI::App* c = app.add_subcommand(
      "render", "off-screen H.264 MP4 (yuv420p) of a scenario's motion, and PNG snapshots");
  args->scenario.add_to(c);
  add_size(c, args->size, o.render, "; --style stick: any size in 16..7680 x 16..4320");
  c->add_option("-o,--out", o.video, "the video file (.mp4)");
  c->add_option("--fps", o.fps, "frames per second of simulated time")->capture_default_str();
  c->add_option("--from", o.from, "time of the first frame [s]; the motion is simulated from 0")
      ->capture_default_str();
  c->add_option("--snapshot", o.snapshot, "also (or only) write one frame as a PNG");
  c->add_option("--snapshot-time", args->snapshot_time,
                "time of the snapshot [s] (default --from)");
  add_style(c, o);
  auto run = [args] {
    RecordSettings s = args->settings;
    parse_size(args->size, s.render);
    const Scenario scenario = args->scenario.load();
    s.duration = scenario.settings().duration;
    if (args->snapshot_time) {
      if (!std::isfinite(*args->snapshot_time))
        throw FieldError("snapshot_time", "must be a finite time [s]");
      s.snapshot_time = *args->snapshot_time;
    }
    s.validate();
    s.validate_picture(scenario.model.get());
    probe_output(s.video);
    probe_output(s.snapshot);
    // the controller's design (which may refuse) comes before any output
    Controller controller = make_controller(scenario, notes_to_stderr());
    std::fprintf(stderr, "render: %s, controller %s, t = %g..%g s at %d fps, %dx%d, %s%s%s\n",
                 scenario.path.c_str(), to_string(controller.kind), s.from, s.duration, s.fps,
                 s.render.width, s.render.height, s.style.c_str(),
                 s.video.empty() ? "" : (", video " + s.video).c_str(),
                 s.snapshot.empty() ? "" : (", snapshot " + s.snapshot).c_str());
    const RecordResult r = record(scenario, controller, s, progress_for("render"));
    progress_done();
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
    return report_run(j, r, "render: the run ");
  };
  Command command{run, ScenarioArgs::flags()};
  command.flags["video"] = "-o";
  return command;
}

Command add_stick(CLI::App& app) {
  struct Args {
    ScenarioArgs scenario;
    StickSettings settings;
    std::string size;
  };
  auto args = std::make_shared<Args>();
  StickSettings& o = args->settings;  // the options fill it, over its defaults
  CLI::App* c = app.add_subcommand(
      "stick", "PNG stick diagram: the chain at evenly spaced instants of the last revolution");
  args->scenario.add_to(c);
  add_size(c, args->size, o.render);
  c->add_option("-o,--out", o.path, "the picture (.png)")->required();
  c->add_option("--instants", o.instants, "poses drawn over the revolution")->capture_default_str();
  auto run = [args] {
    StickSettings s = args->settings;
    parse_size(args->size, s.render);
    const Scenario scenario = args->scenario.load();
    s.duration = scenario.settings().duration;
    s.validate();
    s.render.validate(scenario.model.get());
    probe_output(s.path);
    Controller controller = make_controller(scenario, notes_to_stderr());
    std::fprintf(stderr, "stick: %s, controller %s, %g s, %d instants, %dx%d, out %s\n",
                 scenario.path.c_str(), to_string(controller.kind), s.duration, s.instants,
                 s.render.width, s.render.height, s.path.c_str());
    const StickResult r = draw_stick(scenario, controller, s, progress_for("stick"));
    progress_done();
    nlohmann::json j = summary_json(scenario, r);
    j["picture"] = s.path;
    j["size"] = {s.render.width, s.render.height};
    j["revolution"] = {r.t_from, r.t_to};
    j["period"] = r.t_to - r.t_from;
    j["instants"] = r.instants;
    return report_run(j, r, "stick: the run ");
  };
  Command command{run, ScenarioArgs::flags()};
  command.flags["path"] = "-o";
  return command;
}

}  // namespace gymsim::tools
