#include "plugins/render/stick_diagram.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "plugins/base/atomic_file.h"
#include "plugins/base/field_error.h"
#include "plugins/render/motion_sampler.h"
#include "plugins/render/png_file.h"

namespace gymsim {

void StickSettings::validate() const {
  if (!(duration > 0) || !std::isfinite(duration)) throw FieldError("duration", "must be positive");
  if (instants < 2 || instants > 64) throw FieldError("instants", "must be in [2, 64]");
  if (!(thin > 0 && thin <= 1)) throw FieldError("thin", "must be in (0, 1]");
  if (path.empty()) throw FieldError("path", "is empty: give the PNG to write");
}

nlohmann::json stick_summary_json(const Scenario& scenario, const StickResult& r,
                                  const StickSettings& s) {
  nlohmann::json j = summary_json(scenario, r);
  j["picture"] = s.path;
  j["size"] = {s.render.width, s.render.height};
  j["revolution"] = {r.t_from, r.t_to};
  j["period"] = r.t_to - r.t_from;
  j["instants"] = r.instants;
  return j;
}

RenderSettings StickSettings::plain_scene() {
  RenderSettings r;
  r.scene = SceneStyle::plain;
  return r;
}

StickResult draw_stick(const Scenario& scenario, Controller& controller, const StickSettings& s,
                       const Progress& progress, const Interrupt& interrupt) {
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
      progress, interrupt);
  if (last.empty()) {
    throw std::runtime_error(fmt::format(
        "no full revolution between two section crossings in {} s ({} crossings): try a longer "
        "`duration`",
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

const CommandDoc& stick_doc() {
  static const CommandDoc doc = [] {
    CommandDoc d{"stick",
                 "PNG stick diagram: the chain at evenly spaced instants of the last revolution",
                 scenario_argument_docs()};
    for (const ArgumentDoc& a : picture_argument_docs()) d.arguments.push_back(a);
    d.arguments.push_back({"out", "the picture (.png)"});
    d.arguments.push_back({"instants", "poses drawn over the revolution"});
    return d;
  }();
  return doc;
}

}  // namespace gymsim
