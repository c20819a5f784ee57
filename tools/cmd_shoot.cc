// gymsim shoot: the symmetric periodic giant swing through the handstand at a given qd1.
#include <cstdio>
#include <iostream>

#include "plugins/analysis/periodic_orbit.h"
#include "plugins/base/exit_status.h"
#include "plugins/scenario/scenario.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_shoot(CLI::App& app) {
  struct Args {
    std::string model, guess;
    double qd1 = 0;
    ShootOptions options;
  };
  auto args = std::make_shared<Args>();
  const CommandDoc& doc = shoot_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  c->add_option("model", args->model, doc["model"])->required();
  c->add_option("--qd1", args->qd1, doc["qd1"])->required();
  c->add_option("--guess", args->guess, doc["guess"] + ", comma-separated");
  c->add_option("--tol", args->options.return_tol, doc["tol"])->capture_default_str();
  auto run = [args] {
    const Scenario robot = load_robot(args->model);
    ShootOptions options = args->options;
    if (!args->guess.empty()) {
      const std::vector<double> g = numbers_of("--guess", args->guess);
      options.guess =
          Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
    }
    const nlohmann::json j = shoot_json(robot.model.get(), robot.chain, args->qd1, options);
    std::fprintf(stderr,
                 "shoot: %s, qd1 = %g rad/s, Newton from %s: %d iterations, %zu other "
                 "orbit(s)\n",
                 robot.path.c_str(), args->qd1, options.guess ? "the guess" : "grid-search seeds",
                 j["iterations"].get<int>(), j["others"].size());
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {{"return_tol", "--tol"}}};
}

}  // namespace gymsim::tools
