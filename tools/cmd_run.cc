// gymsim run: a scenario's run headless, its files and its summary.
#include <fmt/format.h>

#include <cstdio>
#include <optional>

#include "plugins/base/field_error.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/run_files.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_run(CLI::App& app) {
  struct Args {
    ScenarioArgs scenario;
    std::optional<std::string> out;
  };
  auto args = std::make_shared<Args>();
  const CommandDoc& doc = run_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  args->scenario.add_to(c, doc);
  c->add_option("--out", args->out, doc["out"]);
  auto run = [args] {
    if (args->out && args->out->empty()) throw FieldError("out", "must name a directory");
    const Scenario scenario = args->scenario.load();
    const std::string out = args->out ? *args->out : "runs/" + scenario.name;
    // the controller's design (which may refuse) comes before any output
    Controller controller = make_controller(scenario, notes_to_stderr());
    RunFiles files(out, scenario.chain.n, scenario.chain.u_limited);
    progress_header(fmt::format("run: {}, controller {}, {:g} s, out {}", scenario.path,
                                controller.name(), scenario.settings().duration, out));
    const RunResult result = run_scenario(scenario, controller, {&files}, progress_for("run"));
    progress_done();
    const nlohmann::json summary = summary_json(scenario, result);
    files.commit(summary);
    return report_run(summary, result, "run ");
  };
  return {run, ScenarioArgs::flags()};
}

}  // namespace gymsim::tools
