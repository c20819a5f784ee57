// gymsim render (videos and snapshots of a scenario's motion) and gymsim stick (a stick
// diagram of its last revolution).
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
void add_size(CLI::App* c, const CommandDoc& doc, std::string& size, std::string& scene,
              const RenderSettings& defaults) {
  scene = to_string(defaults.scene);
  c->add_option("--scene", scene, doc["scene"])->capture_default_str();
  size = fmt::format("{}x{}", defaults.width, defaults.height);
  c->add_option("--size", size, doc["size"] + ", as WxH")->capture_default_str();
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
void add_style(CLI::App* c, const CommandDoc& doc, RecordSettings& o) {
  c->add_option("--style", o.style, doc["style"])->capture_default_str();
  c->add_option("--stick-instants", o.stick_instants, doc["stick_instants"])->capture_default_str();
  c->add_option("--stick-every", o.stick_every, doc["stick_every"])->capture_default_str();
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
  check_distinct_files({{"-o", args.settings.video},
                        {"--snapshot", args.settings.snapshot},
                        {"the scenario", args.scenario.path, false},
                        {"--compare", args.compare, false}});
  const Scenario scenario = args.scenario.load();
  // an error of the right-hand run says it is that run's
  const auto right_hand = [&](auto make) {
    try {
      return make();
    } catch (const std::exception& e) {
      throw std::invalid_argument(std::string("the right-hand run (") +
                                  (args.compare.empty() ? "--compare-set" : "--compare") +
                                  "): " + e.what());
    }
  };
  const std::optional<Scenario> right = right_hand([&] { return compared(args); });
  const RecordSettings s = record_settings(args, scenario);
  probe_output(s.video);
  probe_output(s.snapshot);
  // the controllers' designs (which may refuse) come before any output
  Controller controller = make_controller(scenario, notes_to_stderr());
  std::optional<Controller> right_controller;
  if (right)
    right_controller.emplace(
        right_hand([&] { return make_controller(*right, notes_to_stderr()); }));
  // a plot that does not apply to a controller, before the output
  plots_for(s.plots, scenario, controller);
  if (right) plots_for(s.plots, *right, *right_controller);
  progress_header(
      fmt::format("render: {}, controller {}, t = {:g}..{:g} s at {} fps, {}x{}, {}{}{}{}",
                  scenario.path, controller.name(), s.from, s.duration, s.fps, s.render.width,
                  s.render.height, s.style, s.video.empty() ? "" : ", video " + s.video,
                  s.snapshot.empty() ? "" : ", snapshot " + s.snapshot,
                  right ? ", beside " + right->path + " (" + right_controller->title() + ")" : ""));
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
  const CommandDoc& doc = render_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  args->scenario.add_to(c, doc);
  add_size(c, doc, args->size, args->scene, o.render);
  c->add_option("-o,--out", o.video, doc["out"]);
  c->add_option("--trail", o.trail, doc["trail"])->capture_default_str();
  c->add_option("--fps", o.fps, doc["fps"])->capture_default_str();
  c->add_option("--speed", o.speed, doc["speed"])->capture_default_str();
  c->add_option("--from", o.from, doc["from"])->capture_default_str();
  c->add_option("--crf", o.encoder.crf, doc["crf"])->capture_default_str();
  c->add_option("--snapshot", o.snapshot, doc["snapshot"]);
  c->add_option("--snapshot-time", args->snapshot_time, doc["snapshot_time"]);
  c->add_option("--overlay", args->overlay, doc["overlay"])->capture_default_str();
  c->add_option("--plots", o.plots, doc["plots"])->capture_default_str();
  c->add_option("--compare", args->compare, doc["compare"]);
  c->add_option("--compare-set", args->compare_sets,
                doc["compare_set"] + ", as name=value (repeatable)");
  add_style(c, doc, o);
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
  const CommandDoc& doc = stick_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  args->scenario.add_to(c, doc);
  add_size(c, doc, args->size, args->scene, o.render);
  c->add_option("-o,--out", o.path, doc["out"])->required();
  c->add_option("--instants", o.instants, doc["instants"])->capture_default_str();
  auto run = [args] {
    StickSettings s = args->settings;
    check_distinct_files({{"-o", s.path}, {"the scenario", args->scenario.path, false}});
    parse_size(args->size, s.render);
    s.render.scene = parse_scene_style(args->scene);
    const Scenario scenario = args->scenario.load();
    s.duration = scenario.settings().duration;
    s.validate();
    s.render.validate(scenario.model.get());
    probe_output(s.path);
    Controller controller = make_controller(scenario, notes_to_stderr());
    progress_header(fmt::format("stick: {}, controller {}, {:g} s, {} instants, {}x{}, out {}",
                                scenario.path, controller.name(), s.duration, s.instants,
                                s.render.width, s.render.height, s.path));
    const StickResult r = draw_stick(scenario, controller, s, progress_for("stick"));
    progress_done();
    return report_run(stick_summary_json(scenario, r, s), r, "stick: the run ");
  };
  Command command{run, ScenarioArgs::flags()};
  command.flags["path"] = "-o";
  return command;
}

}  // namespace gymsim::tools
