// A scenario's run: its controller, made by the module its `controller` parameter names
// (control/registry.h), closing the loop from its initial state for run.duration, and the
// summary.json the run reports.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "plugins/base/command_doc.h"
#include "plugins/base/progress.h"
#include "plugins/control/controller.h"
#include "plugins/scenario/scenario.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {

// The controller the scenario names, designed from its parameters. Throws FieldError naming a
// parameter, or another one-line error when the design is refused (an unstable closed loop,
// say). `notify` gets the design's news (each candidate a design tries); `interrupt` is polled
// through the design and the law's redesigns in the run (ControllerSetup::interrupt).
Controller make_controller(const Scenario& scenario, const Notify& notify = {},
                           const Interrupt& interrupt = {});

// What a run may change of the scenario's own settings (run.*).
struct RunOptions {
  std::optional<double> duration;  // instead of run.duration [s]
  bool samples = true;             // false: no trajectory samples (pictures watch the steps)
  Interrupt interrupt;             // polled before every step (base/progress.h); empty: never
};

// With a controller made beforehand (make_controller(scenario), used for this run only).
RunResult run_scenario(const Scenario& scenario, Controller& controller,
                       const Observers& observers = {}, const Progress& progress = {},
                       const RunOptions& options = {});
// With the scenario's own controller, made first.
RunResult run_scenario(const Scenario& scenario, const Observers& observers = {},
                       const Progress& progress = {}, const Interrupt& interrupt = {});

// The summary.json object: scenario, model, controller (the result's controller_name), status,
// message, duration, sections, revolutions, converged, fixed_point, final_state, step_norm,
// time_to_converge, max_abs_u, energy_start, energy_end, wall_seconds, controller_summary (the
// law's keys) and settings (every parameter's effective value).
nlohmann::json summary_json(const Scenario& scenario, const RunResult& result);

// The arguments every command that runs a scenario has: scenario, duration, set (overrides).
std::vector<ArgumentDoc> scenario_argument_docs();
// run: those and out (the run's folder)
const CommandDoc& run_doc();

}  // namespace gymsim
