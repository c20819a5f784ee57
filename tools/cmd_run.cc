// gymsim run SCENARIO.xml [--duration S] [--set K=V]... [--out DIR]
#include <fmt/format.h>

#include <cstdio>
#include <iostream>

#include "plugins/run.h"
#include "plugins/run_files.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_run(CLI::App& app) {
  struct Args {
    std::string scenario, out;
    std::vector<std::string> sets;
    std::optional<double> duration;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "run", "simulate a scenario headless: trajectory.csv, sections.csv, summary.json");
  c->add_option("scenario", args->scenario, "scenario (or robot) MJCF file")->required();
  c->add_option("--duration", args->duration, "simulated time [s] (run.duration)");
  c->add_option("--set", args->sets, "override a parameter, name=value (repeatable)");
  c->add_option("--out", args->out, "output directory (default runs/<scenario>)");
  return [args] {
    std::vector<std::string> sets = args->sets;
    if (args->duration) sets.push_back(fmt::format("run.duration={}", *args->duration));
    const Scenario scenario = load_scenario(args->scenario, sets);
    const std::string out = args->out.empty() ? "runs/" + scenario.name : args->out;
    // the controller's design (which may refuse) comes before any output
    std::unique_ptr<Controller> controller = make_controller(scenario);
    RunFiles files(out, scenario.chain.n, scenario.model->nu);
    std::fprintf(stderr, "run: %s, controller %s, %g s, out %s\n", scenario.path.c_str(),
                 scenario.params.text("controller").c_str(), scenario.params.number("run.duration"),
                 out.c_str());
    const RunResult result =
        run_scenario(scenario, *controller, files, [](double t, double duration, long sections) {
          progress_line(fmt::format("run: t = {:.1f} / {:.1f} s ({:.0f}%), {} sections", t,
                                    duration, 100 * t / duration, sections));
        });
    progress_done();
    const nlohmann::json summary = summary_json(scenario, result);
    files.commit(summary);
    std::cout << summary.dump(2) << std::endl;
    if (result.status != "ok") {
      std::fprintf(stderr, "gymsim: run %s: %s\n", result.status.c_str(), result.message.c_str());
      return 3;
    }
    return 0;
  };
}

}  // namespace gymsim::tools
