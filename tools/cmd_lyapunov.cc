// gymsim lyapunov MODEL.xml --state x1,..,x2n [--duration S] [--transient S] [--history FILE.csv]
// [--png FILE.png]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/analysis/lyapunov.h"
#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
#include "plugins/base/json_output.h"
#include "plugins/scenario/scenario.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

// t, lambda1..lambda_dim: the estimate at each history time
std::string history_csv(const LyapunovResult& r, int dim) {
  std::string text = "t";
  for (int i = 1; i <= dim; ++i) text += fmt::format(",lambda{}", i);
  text += "\n";
  for (size_t k = 0; k < r.history.size(); ++k) {
    text += fmt::format("{}", r.history_t[k]);
    for (Eigen::Index i = 0; i < r.history[k].size(); ++i)
      text += fmt::format(",{}", r.history[k][i]);
    text += "\n";
  }
  return text;
}

}  // namespace

Command add_lyapunov(CLI::App& app) {
  struct Args {
    std::string model, state, history, png;
    LyapunovOptions options;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("lyapunov",
                                   "Lyapunov spectrum of the free motion (QR method), per second");
  c->add_option("model", args->model, "robot (or scenario) MJCF file")->required();
  c->add_option("--state", args->state, "initial state q1..qn,qd1..qdn (use --state=-3.14,...)")
      ->required();
  c->add_option("--duration", args->options.duration, "simulated time accumulated [s]")
      ->capture_default_str();
  c->add_option("--transient", args->options.transient, "time run first without accumulating [s]")
      ->capture_default_str();
  c->add_option("--history", args->history,
                "write the convergence history (t, lambda_1..) to this CSV");
  c->add_option("--png", args->png, "draw the convergence history to this PNG (needs --history)");
  auto run = [args]() -> int {
    const Scenario robot = load_robot(args->model);
    const std::vector<double> s = numbers_of("--state", args->state);
    const int n = robot.chain.n;
    if (static_cast<int>(s.size()) != 2 * n) {
      throw std::invalid_argument(
          fmt::format("--state needs {} values (q, qd), got {}", 2 * n, s.size()));
    }
    args->options.validate();
    if (!args->png.empty() && args->history.empty())
      throw std::invalid_argument("--png needs --history FILE.csv");
    probe_output(args->png);
    std::unique_ptr<AtomicFile> history;
    if (!args->history.empty()) history = std::make_unique<AtomicFile>(args->history);
    std::fprintf(stderr, "lyapunov: %s, %g s (after %g s transient), QR every 1 ms step\n",
                 robot.path.c_str(), args->options.duration, args->options.transient);
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(s.data(), 2 * n);
    const LyapunovResult r =
        lyapunov_spectrum(robot.model.get(), x.head(n), x.tail(n), args->options);
    nlohmann::json j;
    j["spectrum"] = vector_json(r.spectrum);
    j["per"] = "second";
    j["sum"] = r.spectrum.sum();
    j["elapsed"] = r.elapsed;
    j["status"] = to_string(r.status);
    j["method"] = "QR (Benettin 1980) on per-step transition Jacobians";
    if (history) {
      history->write(history_csv(r, 2 * n));
      history->commit();
      j["history"] = args->history;
      if (!args->png.empty()) {
        run_figure_script(GYMSIM_ANALYSIS_SCRIPT,
                          {"lyapunov", args->history, "-o", args->png, "--quiet"});
        j["png"] = args->png;
      }
    }
    std::cout << j.dump(2) << std::endl;
    return r.status == RunStatus::ok ? kExitOk : kExitRunNotOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
