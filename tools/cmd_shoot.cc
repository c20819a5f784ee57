// gymsim shoot MODEL.xml --qd1 V [--guess A,B]
#include <cstdio>
#include <iostream>

#include "plugins/analysis/periodic_orbit.h"
#include "plugins/base/exit_status.h"
#include "plugins/base/json_output.h"
#include "plugins/scenario/scenario.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_shoot(CLI::App& app) {
  struct Args {
    std::string model, guess;
    double qd1 = 0, tol = 1e-6;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("shoot", "find the symmetric periodic giant swing through the handstand");
  c->add_option("model", args->model, "robot (or scenario) MJCF file")->required();
  c->add_option("--qd1", args->qd1, "qd1 at the handstand [rad/s]")->required();
  c->add_option("--guess", args->guess,
                "start for qd2..qdn, comma-separated (default: grid search)");
  c->add_option("--tol", args->tol,
                "largest |P(x0) - x0| after a revolution of an orbit (default 1e-6)");
  auto run = [args] {
    const Scenario robot = load_robot(args->model);
    ShootOptions options;
    options.return_tol = args->tol;
    if (!args->guess.empty()) {
      const std::vector<double> g = numbers_of("--guess", args->guess);
      options.guess =
          Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
    }
    const PeriodicOrbit orbit =
        find_symmetric_orbit(robot.model.get(), robot.chain, args->qd1, options);
    std::fprintf(stderr, "shoot: %s, qd1 = %g rad/s, Newton from %s: %d iterations\n",
                 robot.path.c_str(), args->qd1, options.guess ? "the guess" : "grid-search seeds",
                 orbit.iterations);
    const nlohmann::json j = {{"x0", vector_json(orbit.x0)},
                              {"period", orbit.period},
                              {"residual", orbit.residual},
                              {"boundary_residual", orbit.boundary},
                              {"iterations", orbit.iterations}};
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {{"return_tol", "--tol"}}};
}

}  // namespace gymsim::tools
