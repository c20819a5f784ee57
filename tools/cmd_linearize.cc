// gymsim linearize: the Poincare map's Jacobians A, B at a section state.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/analysis/linearize.h"
#include "plugins/base/exit_status.h"
#include "plugins/scenario/scenario.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_linearize(CLI::App& app) {
  struct Args {
    std::string model, state;
    LinearizeOptions options;
    bool variational = false;
  };
  auto args = std::make_shared<Args>();
  const CommandDoc& doc = linearize_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  c->add_option("model", args->model, doc["model"])->required();
  c->add_option("--state", args->state, doc["state"] + ", comma-separated (use --state=-3.14,...)")
      ->required();
  c->add_option("--tau", args->options.tau, doc["tau"]);
  c->add_option("--input-step", args->options.input_step, doc["input_step"])->capture_default_str();
  c->add_flag("--full", args->options.full, doc["full"]);
  c->add_option("--threads", args->options.threads, doc["threads"])->capture_default_str();
  c->add_flag("--variational", args->variational, doc["variational"]);
  auto run = [args] {
    const Scenario robot = load_scenario(args->model);
    const std::vector<double> s = numbers_of("--state", args->state);
    const Eigen::VectorXd x =
        Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    const Section section = robot.section();
    const nlohmann::json j =
        linearize_json(robot.model.get(), section, x, args->options, args->variational);
    std::fprintf(stderr,
                 "linearize: %s at section q%d = %g, tau = %g s, %s coordinates, T = %.6f s\n",
                 robot.path.c_str(), section.joint + 1, section.level, j["tau"].get<double>(),
                 args->options.full ? "full" : "section", j["return_time"].get<double>());
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
