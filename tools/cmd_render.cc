// gymsim render SCENARIO.xml -o FILE.mp4 [--duration S] [--from S] [--fps N] [--speed K]
//     [--size WxH] [--scene gym|plain] [--trail S] [--snapshot FILE.png] [--snapshot-time S]
//     [--overlay on|off] [--plots LIST] [--style video|stick] [--stick-instants N]
//     [--stick-every S] [--compare B.xml] [--compare-set K=V]... [--set K=V]...
// gymsim stick SCENARIO.xml -o FILE.png [--duration S] [--instants N] [--size WxH] [--set K=V]...
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <regex>

#include "plugins/base/exit_status.h"
#include "plugins/base/field_error.h"
#include "plugins/render/insets.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_diagram.h"
#include "plugins/scenario/scenario_run.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

// --size WxH and --scene, their defaults the picture's own; the sizes themselves are checked by
// RenderSettings
void add_size(CLI::App* c, std::string& size, std::string& scene, const RenderSettings& defaults,
              const std::string& more = "") {
  scene = to_string(defaults.scene);
  c->add_option("--scene", scene,
                "behind the chain: gym (a backdrop, the ground, the bar's frame; a model's own "
                "floor is kept) or plain (a white wall)")
      ->capture_default_str();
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

namespace {

struct RenderArgs {
  ScenarioArgs scenario;
  RecordSettings settings;
  std::string size, scene, compare;
  std::vector<std::string> compare_sets;
  std::optional<double> snapshot_time;
  std::string overlay = "on";
};

// the settings from the arguments, checked against the scenario
RecordSettings record_settings(const RenderArgs& args, const Scenario& scenario) {
  RecordSettings s = args.settings;
  parse_size(args.size, s.render);
  s.render.scene = parse_scene_style(args.scene);
  s.duration = scenario.settings().duration;
  if (args.snapshot_time) {
    if (!std::isfinite(*args.snapshot_time))
      throw FieldError("snapshot_time", "must be a finite time [s]");
    s.snapshot_time = *args.snapshot_time;
  }
  if (args.overlay != "on" && args.overlay != "off")
    throw FieldError("overlay", "'" + args.overlay + "': expected on or off");
  s.render.overlay = args.overlay == "on";
  s.validate();
  s.validate_picture(scenario.model.get());
  return s;
}

// the run on the right of a comparison: another file, or the same with other parameters
std::optional<Scenario> compared(const RenderArgs& args) {
  if (args.compare.empty() && args.compare_sets.empty()) return std::nullopt;
  ScenarioArgs other = args.scenario;
  if (!args.compare.empty()) other.path = args.compare;
  for (const std::string& set : args.compare_sets) other.sets.push_back(set);
  return other.load();
}

int render_command(const RenderArgs& args) {
  const Scenario scenario = args.scenario.load();
  const std::optional<Scenario> right = compared(args);
  const RecordSettings s = record_settings(args, scenario);
  probe_output(s.video);
  probe_output(s.snapshot);
  // the controllers' designs (which may refuse) come before any output
  Controller controller = make_controller(scenario, notes_to_stderr());
  std::optional<Controller> right_controller;
  if (right) right_controller.emplace(make_controller(*right, notes_to_stderr()));
  // a plot that does not apply to a controller, before the output
  plots_for(s.plots, scenario, controller);
  if (right) plots_for(s.plots, *right, *right_controller);
  std::fprintf(
      stderr, "render: %s, controller %s, t = %g..%g s at %d fps, %dx%d, %s%s%s%s\n",
      scenario.path.c_str(), controller.name().c_str(), s.from, s.duration, s.fps, s.render.width,
      s.render.height, s.style.c_str(), s.video.empty() ? "" : (", video " + s.video).c_str(),
      s.snapshot.empty() ? "" : (", snapshot " + s.snapshot).c_str(),
      right ? (", beside " + right->path + " (" + right_controller->title() + ")").c_str() : "");
  std::vector<RecordedRun> runs{{&scenario, &controller, right ? controller.title() : ""}};
  if (right) runs.push_back({&*right, &*right_controller, right_controller->title()});
  std::vector<RunResult> others;
  const RecordResult r = record_side_by_side(runs, s, progress_for("render"), {}, &others);
  progress_done();
  nlohmann::json j = record_summary_json(scenario, r, s);
  if (right) j["compare"] = summary_json(*right, others.at(0));
  return report_run(j, r, "render: the run ");
}

}  // namespace

Command add_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  RecordSettings& o = args->settings;  // the options fill it, over its defaults
  CLI::App* c = app.add_subcommand(
      "render", "off-screen H.264 MP4 (yuv420p) of a scenario's motion, and PNG snapshots");
  args->scenario.add_to(c);
  add_size(c, args->size, args->scene, o.render,
           "; --style stick: any size in 16..7680 x 16..4320");
  c->add_option("-o,--out", o.video, "the video file (.mp4)");
  c->add_option("--trail", o.trail, "seconds of the toes' path drawn behind them (0: none)")
      ->capture_default_str();
  c->add_option("--fps", o.fps, "frames per second of simulated time")->capture_default_str();
  c->add_option("--speed", o.speed,
                "simulated seconds per second of video, a whole number (every speed-th frame "
                "of the fps clock)")
      ->capture_default_str();
  c->add_option("--from", o.from, "time of the first frame [s]; the motion is simulated from 0")
      ->capture_default_str();
  c->add_option("--crf", o.encoder.crf,
                "libx264's constant quality, 0 (lossless) to 51 (smallest file)")
      ->capture_default_str();
  c->add_option("--snapshot", o.snapshot, "also (or only) write one frame as a PNG");
  c->add_option("--snapshot-time", args->snapshot_time,
                "time of the snapshot [s] (default --from)");
  c->add_option("--overlay", args->overlay, "the numbers in the top-left corner: on or off")
      ->capture_default_str();
  c->add_option("--plots", o.plots,
                "insets: a comma list of " + plot_names() +
                    ", or none; auto: those that apply to the controller")
      ->capture_default_str();
  c->add_option("--compare", args->compare,
                "another scenario, drawn on the right of this one: same camera, same clock, "
                "each labelled");
  c->add_option("--compare-set", args->compare_sets,
                "the scenario on the right is this one with this override, name=value "
                "(repeatable; with --compare, over that one)");
  add_style(c, o);
  Command command{[args] { return render_command(*args); }, ScenarioArgs::flags()};
  command.flags["video"] = "-o";
  return command;
}

Command add_stick(CLI::App& app) {
  struct Args {
    ScenarioArgs scenario;
    StickSettings settings;
    std::string size, scene;
  };
  auto args = std::make_shared<Args>();
  StickSettings& o = args->settings;  // the options fill it, over its defaults
  CLI::App* c = app.add_subcommand(
      "stick", "PNG stick diagram: the chain at evenly spaced instants of the last revolution");
  args->scenario.add_to(c);
  add_size(c, args->size, args->scene, o.render);
  c->add_option("-o,--out", o.path, "the picture (.png)")->required();
  c->add_option("--instants", o.instants, "poses drawn over the revolution")->capture_default_str();
  auto run = [args] {
    StickSettings s = args->settings;
    parse_size(args->size, s.render);
    s.render.scene = parse_scene_style(args->scene);
    const Scenario scenario = args->scenario.load();
    s.duration = scenario.settings().duration;
    s.validate();
    s.render.validate(scenario.model.get());
    probe_output(s.path);
    Controller controller = make_controller(scenario, notes_to_stderr());
    std::fprintf(stderr, "stick: %s, controller %s, %g s, %d instants, %dx%d, out %s\n",
                 scenario.path.c_str(), controller.name().c_str(), s.duration, s.instants,
                 s.render.width, s.render.height, s.path.c_str());
    const StickResult r = draw_stick(scenario, controller, s, progress_for("stick"));
    progress_done();
    return report_run(stick_summary_json(scenario, r, s), r, "stick: the run ");
  };
  Command command{run, ScenarioArgs::flags()};
  command.flags["path"] = "-o";
  return command;
}

}  // namespace gymsim::tools
