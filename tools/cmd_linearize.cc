// gymsim linearize MODEL.xml --state x1,..,x2n [--tau S] [--full] [--threads N] [--variational]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/analysis/linearize.h"
#include "plugins/base/exit_status.h"
#include "plugins/base/json_output.h"
#include "plugins/scenario/scenario.h"
#include "plugins/sim/parallel.h"
#include "tools/commands.h"

namespace gymsim::tools {
Command add_linearize(CLI::App& app) {
  struct Args {
    std::string model, state;
    LinearizeOptions options;
    bool variational = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c =
      app.add_subcommand("linearize", "finite-difference Jacobians A, B of the Poincare map");
  c->add_option("model", args->model, "robot (or scenario) MJCF file")->required();
  c->add_option("--state", args->state, "section state q1..qn,qd1..qdn (use --state=-3.14,...)")
      ->required();
  c->add_option("--tau", args->options.tau,
                fmt::format("pulse length [s], from one model timestep to {} s and shorter than "
                            "the return time",
                            kMaxPulse))
      ->capture_default_str();
  c->add_option("--input-step", args->options.input_step,
                "input difference [N m] (at most half the actuator's room)")
      ->capture_default_str();
  c->add_flag("--full", args->options.full, "keep q1 (the paper's 2n coordinates) instead of 2n-1");
  c->add_option("--threads", args->options.threads,
                fmt::format("rollout threads, at most {} (0: one per core)", max_threads()))
      ->capture_default_str();
  c->add_flag("--variational", args->variational,
              "also the variational A (per-step transition Jacobians) and its difference");
  auto run = [args] {
    const Scenario robot = load_scenario(args->model);
    const std::vector<double> s = numbers_of("--state", args->state);
    const Eigen::VectorXd x =
        Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    const Section section = robot.section();
    const PoincareLinearization lin =
        linearize_poincare_map(robot.model.get(), section, x, args->options);
    std::fprintf(stderr,
                 "linearize: %s at section q%d = %g, tau = %g s, %s coordinates, T = %.6f s\n",
                 robot.path.c_str(), section.joint + 1, section.level, args->options.tau,
                 args->options.full ? "full" : "section", lin.return_time);
    nlohmann::json j;
    j["coordinates"] = lin.coords.names();
    j["A"] = matrix_json(lin.A);
    j["B"] = matrix_json(lin.B);
    j["input_steps"] = vector_json(lin.input_steps);
    j["eigenvalues"] = eigenvalues_json(lin.A);
    j["return_time"] = lin.return_time;
    j["tau"] = args->options.tau;
    if (args->variational) {
      const Eigen::MatrixXd Av =
          variational_poincare_jacobian(robot.model.get(), section, x, args->options);
      j["A_variational"] = matrix_json(Av);
      j["relative_difference"] = (Av - lin.A).norm() / lin.A.norm();
    }
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
