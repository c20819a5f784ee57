// gymsim lyapunov: the Lyapunov spectrum of the free motion, and its convergence history.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/analysis/lyapunov.h"
#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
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
  const CommandDoc& doc = lyapunov_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  c->add_option("model", args->model, doc["model"])->required();
  c->add_option("--state", args->state, doc["state"] + ", comma-separated (use --state=-3.14,...)")
      ->required();
  c->add_option("--duration", args->options.duration, doc["duration"])->capture_default_str();
  c->add_option("--transient", args->options.transient, doc["transient"])->capture_default_str();
  c->add_option("--history", args->history, doc["history"]);
  c->add_option("--png", args->png, doc["png"]);
  auto run = [args]() -> int {
    check_distinct_files(
        {{"--history", args->history}, {"--png", args->png}, {"the model", args->model, false}});
    const Scenario robot = load_robot(args->model);
    const std::vector<double> s = numbers_of("--state", args->state);
    const Eigen::VectorXd x =
        Eigen::Map<const Eigen::VectorXd>(s.data(), static_cast<Eigen::Index>(s.size()));
    check_state(robot.model.get(), x);
    args->options.validate();
    if (!args->png.empty() && args->history.empty())
      throw std::invalid_argument("--png needs --history FILE.csv");
    probe_output(args->png);
    std::unique_ptr<AtomicFile> history;
    if (!args->history.empty()) history = std::make_unique<AtomicFile>(args->history);
    progress_header(fmt::format("lyapunov: {}, {:g} s (after {:g} s transient), QR every step",
                                robot.path, args->options.duration, args->options.transient));
    const LyapunovResult r = lyapunov_spectrum(robot.model.get(), x, args->options);
    nlohmann::json j = r.to_json();
    if (r.status != RunStatus::ok) {
      // no spectrum: the history (if asked for) stays unwritten, the old one kept
      std::cout << j.dump(2) << std::endl;
      std::fprintf(stderr,
                   "gymsim: lyapunov: the motion diverged after %g s (a state beyond MuJoCo's "
                   "limit): no spectrum%s\n",
                   r.elapsed, history ? "; --history not written" : "");
      return kExitRunNotOk;
    }
    if (history) {
      history->write(history_csv(r, static_cast<int>(x.size())));
      history->commit();
      j["history"] = args->history;
      if (!args->png.empty()) {
        run_figure_script(shipped_path("tools/plot_analysis.py"),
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
