// gymsim bench: speed ratios measured in one run (not a test; numbers depend on the machine).
//   steps per second: bare mj_step vs gymsim's loop free, with DDFC, with composite control
//   linearize: 2 threads vs 1;  sweep: runs per second on 2 threads vs 1
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/controller.h"
#include "plugins/linearize.h"
#include "plugins/parallel.h"
#include "plugins/periodic_orbit.h"
#include "plugins/run.h"
#include "plugins/sweep.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double best_seconds(int repeats, F f) {
  double best = INFINITY;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

// steps per second of plain mj_step on the scenario's robot (no gymsim in the loop)
double bare_steps_per_second(const Scenario& s, long steps) {
  ModelPtr m = copy_model(s.model.get());
  DataPtr d = make_data(m.get());
  const double seconds = best_seconds(3, [&] {
    mj_resetData(m.get(), d.get());
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = s.initial_qpos();
    Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = s.initial_qvel();
    for (long i = 0; i < steps; ++i) mj_step(m.get(), d.get());
  });
  return static_cast<double>(steps) / seconds;
}

// steps per second of gymsim's loop with the scenario's controller; each
// repetition gets a fresh controller, designed before the clock starts
double loop_steps_per_second(const Scenario& s, double duration) {
  constexpr int kRepeats = 3;
  std::vector<std::unique_ptr<Controller>> controllers;
  for (int i = 0; i < kRepeats; ++i) controllers.push_back(make_controller(s));
  NullSink sink;
  int next = 0;
  const double seconds =
      best_seconds(kRepeats, [&] { run_scenario(s, *controllers[next++], sink); });
  return duration / s.model->opt.timestep / seconds;
}

}  // namespace

Command add_bench(CLI::App& app) {
  struct Args {
    double duration = 20;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand("bench", "speed ratios measured in one run, printed as JSON");
  c->add_option("--duration", args->duration, "simulated seconds per loop measurement")
      ->capture_default_str();
  return [args] {
    const std::string models = GYMSIM_MODELS_DIR;
    const std::string d = fmt::format("run.duration={}", args->duration);
    const long steps = static_cast<long>(args->duration / 0.001);
    nlohmann::json j;
    std::fprintf(stderr, "bench: bare mj_step (before any control binding exists)\n");
    // bare first: once a binding exists, mjcb_control is set for the whole process
    const Scenario free =
        load_scenario(models + "/scenarios/free-grm1-case1.xml", {d, "run.log_dt=0.01"});
    const Scenario ddfc =
        load_scenario(models + "/scenarios/ddfc-grm2.xml", {d, "run.log_dt=0.01"});
    const double bare_gymnast = bare_steps_per_second(free, steps);
    const bool have_composite =
        std::filesystem::exists(models + "/scenarios/composite-acrobot.xml");
    std::optional<Scenario> composite;
    double bare_acrobot = 0;
    if (have_composite) {
      composite.emplace(
          load_scenario(models + "/scenarios/composite-acrobot.xml", {d, "run.log_dt=0.01"}));
      bare_acrobot = bare_steps_per_second(*composite, steps);
    }
    std::fprintf(stderr, "bench: gymsim run (free, ddfc%s)\n", have_composite ? ", composite" : "");
    const double free_rate = loop_steps_per_second(free, args->duration);
    const double ddfc_rate = loop_steps_per_second(ddfc, args->duration);
    j["steps_per_second"] = {
        {"bare_mj_step_gymnast", bare_gymnast}, {"run_free", free_rate}, {"run_ddfc", ddfc_rate}};
    j["ratio_run_free_to_bare"] = free_rate / bare_gymnast;
    j["ratio_run_ddfc_to_bare"] = ddfc_rate / bare_gymnast;
    if (composite) {
      const double composite_rate = loop_steps_per_second(*composite, args->duration);
      j["steps_per_second"]["bare_mj_step_acrobot"] = bare_acrobot;
      j["steps_per_second"]["run_composite"] = composite_rate;
      j["ratio_run_composite_to_bare"] = composite_rate / bare_acrobot;
    }
    j["target_run_to_bare"] = ">= 0.8";

    std::fprintf(stderr, "bench: linearize, 1 and 2 threads\n");
    const Scenario robot = load_robot(models + "/gymnast-grm1.xml");
    ShootOptions shoot;
    shoot.guess = Eigen::Vector2d(-0.278, 4.383);
    const PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, 7.483, shoot);
    LinearizeOptions one, two;
    one.threads = 1;
    two.threads = 2;
    const Section section = robot.section();
    const double t1 =
        best_seconds(5, [&] { linearize_poincare_map(robot.model.get(), section, orbit.x0, one); });
    const double t2 =
        best_seconds(5, [&] { linearize_poincare_map(robot.model.get(), section, orbit.x0, two); });
    j["linearize_seconds"] = {{"threads_1", t1}, {"threads_2", t2}};
    j["ratio_linearize_parallel_to_serial"] = t2 / t1;
    j["target_linearize"] = "<= 0.6";

    std::fprintf(stderr, "bench: sweep of 8 free runs, 1 and 2 threads\n");
    SweepOptions sweep;
    sweep.axes = {parse_axis("initial.qvel.0=7:8:8")};
    sweep.overrides = {"run.duration=10"};
    sweep.threads = 1;
    const std::string scenario = models + "/scenarios/free-grm1-case1.xml";
    const double s1 = best_seconds(3, [&] { run_sweep(scenario, sweep); });
    sweep.threads = 2;
    const double s2 = best_seconds(3, [&] { run_sweep(scenario, sweep); });
    j["sweep_runs_per_second"] = {{"threads_1", 8 / s1}, {"threads_2", 8 / s2}};
    j["ratio_sweep_2_to_1_threads"] = s1 / s2;
    j["target_sweep"] = ">= 1.8";
    j["cores"] = resolve_threads(0);
    std::cout << j.dump(2) << std::endl;
    return 0;
  };
}

}  // namespace gymsim::tools
