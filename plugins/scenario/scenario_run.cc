#include "plugins/scenario/scenario_run.h"

#include <algorithm>
#include <cmath>

#include "plugins/base/json_output.h"
#include "plugins/control/registry.h"

namespace gymsim {

Controller make_controller(const Scenario& scenario, const Notify& notify,
                           const Interrupt& interrupt) {
  const ControllerModule* module = controller_module(scenario.controller());
  if (!module) return {};
  const Section section = scenario.section();
  const ControllerSetup setup{scenario.model.get(),
                              scenario.chain,
                              section,
                              scenario.initial_qpos(),
                              scenario.initial_qvel(),
                              scenario.path,
                              scenario.params,
                              notify,
                              interrupt};
  return module->make(setup);
}

RunResult run_scenario(const Scenario& scenario, Controller& controller, const Observers& observers,
                       const Progress& progress, const RunOptions& options) {
  RunSpec spec = scenario.run_spec();  // run.converge_tol as the scenario sets it
  if (options.duration) spec.settings.duration = *options.duration;
  if (!options.samples) {
    // none are kept: one sample interval as long as the run, in whole model steps (so no note
    // says the user's run.log_dt was changed)
    const double h = spec.model->opt.timestep;
    spec.settings.log_dt = std::max(1.0, std::ceil(spec.settings.duration / h)) * h;
  }
  spec.interrupt = options.interrupt;
  RunResult r = run_controller(spec, controller, observers, progress);
  r.notes.insert(r.notes.begin(), scenario.notes.begin(), scenario.notes.end());
  return r;
}

RunResult run_scenario(const Scenario& scenario, const Observers& observers,
                       const Progress& progress, const Interrupt& interrupt) {
  Controller controller = make_controller(scenario);
  return run_scenario(scenario, controller, observers, progress, {std::nullopt, true, interrupt});
}

nlohmann::json summary_json(const Scenario& scenario, const RunResult& r) {
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["model"] = scenario.path;
  j["controller"] = r.controller_name;
  j["status"] = to_string(r.status);
  if (!r.message.empty()) j["message"] = r.message;
  j["duration"] = r.t_end;
  j["sections"] = r.sections;
  j["revolutions"] = r.revolutions;
  j["converged"] = r.converged;
  j["fixed_point"] = r.fixed_point.size() ? vector_json(r.fixed_point) : nlohmann::json(nullptr);
  j["final_state"] = vector_json(r.final_state);
  j["step_norm"] = number_or_null(r.step_norm);
  j["time_to_converge"] =
      r.t_converged >= 0 ? nlohmann::json(r.t_converged) : nlohmann::json(nullptr);
  j["max_abs_u"] = r.max_abs_u;
  j["max_abs_u_commanded"] = r.max_abs_u_commanded;
  j["steps"] = r.steps;
  j["saturated_steps"] = r.saturated_steps;
  j["split_steps"] = r.split_steps;
  if (scenario.chain.u_limited) {
    nlohmann::json lower = nlohmann::json::array(), upper = nlohmann::json::array();
    for (Eigen::Index i = 0; i < scenario.chain.u_lower.size(); ++i) {
      lower.push_back(number_or_null(scenario.chain.u_lower[i]));
      upper.push_back(number_or_null(scenario.chain.u_upper[i]));
    }
    j["torque_range"] = {{"lower", lower}, {"upper", upper}};
  }
  if (!r.constraints.empty()) j["constraints"] = r.constraints;
  if (!r.notes.empty()) j["notes"] = r.notes;
  j["energy_start"] = r.energy_start;
  j["energy_end"] = r.energy_end;
  j["wall_seconds"] = r.wall_seconds;
  if (!r.controller.empty()) j["controller_summary"] = r.controller;
  j["settings"] = scenario.params.effective();
  return j;
}

std::vector<ArgumentDoc> scenario_argument_docs() {
  return {{"scenario", "the scenario (or robot) MJCF file"},
          {"duration", "simulated time from t = 0 [s] (the parameter run.duration)"},
          {"set",
           "parameters to override, each a name and its value (docs/parameters.md lists "
           "them)"}};
}

const CommandDoc& run_doc() {
  static const CommandDoc doc = [] {
    CommandDoc d{"run", "simulate a scenario headless: trajectory.csv, sections.csv, summary.json",
                 scenario_argument_docs()};
    d.arguments.push_back({"out", "the run's folder (default runs/<scenario>)"});
    return d;
  }();
  return doc;
}

}  // namespace gymsim
