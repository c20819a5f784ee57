// The multi-exposure stick diagram of one period (paper 1, Fig. 5c, 6c, 8c) as a PNG.
#pragma once

#include <string>

#include "plugins/base/progress.h"
#include "plugins/control/controller.h"
#include "plugins/render/offscreen_renderer.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

// A stick diagram's settings (stick_doc() says what each argument means).
struct StickSettings {
  double duration = ClosedLoopSettings{}.duration;  // [s], the run's
  int instants = 16;
  double thin = 0.5;                      // link and joint radii relative to the video's
  std::string path;                       // the PNG
  RenderSettings render = plain_scene();  // the papers' figures: a white wall behind

  static RenderSettings plain_scene();

  void validate() const;  // throws FieldError
};

// stick: scenario, duration (the last revolution before it is drawn), set, out (the PNG),
// instants, size, scene
const CommandDoc& stick_doc();

struct StickResult : RunResult {
  double t_from = 0, t_to = 0;  // the revolution drawn: two successive section crossings [s]
  int instants = 0;
};

// The chain at `instants` evenly spaced times of the last full revolution (between the last two
// section crossings) within `duration`, the earliest palest. Throws std::runtime_error if the
// run has fewer than two crossings.
// The summary a stick diagram reports: the run's (summary_json), the picture, its size, the
// revolution drawn and its period, the instants.
nlohmann::json stick_summary_json(const Scenario& scenario, const StickResult& result,
                                  const StickSettings& settings);

StickResult draw_stick(const Scenario& scenario, Controller& controller,
                       const StickSettings& settings, const Progress& progress = {},
                       const Interrupt& interrupt = {});

}  // namespace gymsim
