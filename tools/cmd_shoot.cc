// gymsim shoot MODEL.xml --qd1 V [--guess A,B]
#include <iostream>

#include "plugins/periodic_orbit.h"
#include "plugins/scenario.h"
#include "plugins/text.h"
#include "tools/commands.h"

namespace gymsim::tools {

Command add_shoot(CLI::App& app) {
  struct Args {
    std::string model, guess;
    double qd1 = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("shoot", "find the symmetric periodic giant swing through the handstand");
  c->add_option("model", args->model, "robot (or scenario) MJCF file")->required();
  c->add_option("--qd1", args->qd1, "qd1 at the handstand [rad/s]")->required();
  c->add_option("--guess", args->guess,
                "start for qd2..qdn, comma-separated (default: grid search)");
  return [args] {
    const Scenario robot = load_robot(args->model);
    ShootOptions options;
    if (!args->guess.empty()) {
      const std::vector<double> g = parse_numbers(args->guess);
      options.guess =
          Eigen::Map<const Eigen::VectorXd>(g.data(), static_cast<Eigen::Index>(g.size()));
    }
    const PeriodicOrbit orbit =
        find_symmetric_orbit(robot.model.get(), robot.chain, args->qd1, options);
    std::fprintf(stderr, "shoot: %s, qd1 = %g rad/s, Newton from %s: %d iterations\n",
                 robot.path.c_str(), args->qd1, options.guess ? "the guess" : "grid-search seeds",
                 orbit.iterations);
    nlohmann::json j;
    j["x0"] = std::vector<double>(orbit.x0.data(), orbit.x0.data() + orbit.x0.size());
    j["period"] = orbit.period;
    j["residual"] = orbit.residual;
    j["boundary_residual"] = orbit.boundary;
    j["iterations"] = orbit.iterations;
    std::cout << j.dump(2) << std::endl;
    return 0;
  };
}

}  // namespace gymsim::tools
