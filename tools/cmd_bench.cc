// gymsim bench: speed ratios measured in one run (not a test; numbers depend on the machine).
//   steps per second: bare mj_step vs gymsim's loop free, with DDFC, with composite control
//   linearize: 2 threads vs 1;  sweep: runs per second on 2 threads vs 1
//   ddfc auto design: as it is vs sequential with trials as long as the run
#include <fmt/format.h>

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/analysis/linearize.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/base/exit_status.h"
#include "plugins/batch/sweep.h"
#include "plugins/control/ddfc/ddfc_auto_design.h"
#include "plugins/control/ddfc/ddfc_module.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/parallel.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double seconds(F f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Each timed loop once per round, for `rounds` rounds, best of each: interleaved, so a
// slow spell of the machine touches every loop alike rather than one of a ratio's two ends.
std::vector<double> best_interleaved(int rounds, const std::vector<std::function<void()>>& loops) {
  std::vector<double> best(loops.size(), INFINITY);
  for (int r = 0; r < rounds; ++r) {
    for (size_t i = 0; i < loops.size(); ++i) best[i] = std::min(best[i], seconds(loops[i]));
  }
  return best;
}

// Runs f with this thread pinned to core `cpu` (then restores the affinity), so that the
// two ends of a single-thread ratio run on one core: the cores of a virtual machine can
// differ by tens of per cent at times. Unpinned if the system refuses.
template <class F>
void pinned(int cpu, F f) {
  cpu_set_t old, one;
  CPU_ZERO(&one);
  if (cpu >= 0) CPU_SET(cpu, &one);
  const bool ok = cpu >= 0 && pthread_getaffinity_np(pthread_self(), sizeof old, &old) == 0 &&
                  pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0;
  f();
  if (ok) pthread_setaffinity_np(pthread_self(), sizeof old, &old);
}

// plain mj_step on the scenario's robot from its start (no gymsim in the loop)
std::function<void()> bare_loop(const Scenario& s, long steps, ModelPtr& m, DataPtr& d) {
  m = copy_model(s.model.get());
  d = make_data(m.get());
  return [&s, steps, &m, &d] {
    mj_resetData(m.get(), d.get());
    Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = s.initial_qpos();
    Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = s.initial_qvel();
    for (long i = 0; i < steps; ++i) mj_step(m.get(), d.get());
  };
}

// gymsim's loop with the scenario's controller; each round gets a fresh controller,
// designed before the clock starts
std::function<void()> controlled_loop(const Scenario& s, int rounds,
                                      std::vector<Controller>& controllers) {
  for (int i = 0; i < rounds; ++i) controllers.push_back(make_controller(s));
  return
      [&s, &controllers, next = size_t{0}]() mutable { run_scenario(s, controllers.at(next++)); };
}

constexpr int kRounds = 3;

// steps per second of bare mj_step and of gymsim's loop (free, DDFC, composite)
void bench_loops(const std::string& models, double duration, nlohmann::json& j) {
  const std::string d = fmt::format("run.duration={}", duration);
  const long steps = static_cast<long>(duration / 0.001);
  std::fprintf(stderr, "bench: bare mj_step (before any control binding exists)\n");
  const Scenario free =
      load_scenario(models + "/scenarios/free-grm1-case1.xml", {d, "run.log_dt=0.01"});
  const Scenario ddfc = load_scenario(models + "/scenarios/ddfc-grm2.xml", {d, "run.log_dt=0.01"});
  const Scenario composite =
      load_scenario(models + "/scenarios/composite-acrobot.xml", {d, "run.log_dt=0.01"});
  ModelPtr mg, ma;
  DataPtr dg, da;
  const std::vector<std::function<void()>> bare = {bare_loop(free, steps, mg, dg),
                                                   bare_loop(composite, steps, ma, da)};
  std::vector<double> bare_s, loop_s;
  const int cpu = sched_getcpu();
  // bare first: once a binding exists, mjcb_control is set for the whole process
  pinned(cpu, [&] { bare_s = best_interleaved(kRounds, bare); });
  std::fprintf(stderr, "bench: gymsim run (free, ddfc, composite), interleaved, on core %d\n", cpu);
  std::vector<Controller> cf, cd, cc;  // designed unpinned, before the clock
  const std::vector<std::function<void()>> loops = {controlled_loop(free, kRounds, cf),
                                                    controlled_loop(ddfc, kRounds, cd),
                                                    controlled_loop(composite, kRounds, cc)};
  pinned(cpu, [&] { loop_s = best_interleaved(kRounds, loops); });
  const double step_count = duration / free.model->opt.timestep;
  const double bare_gymnast = static_cast<double>(steps) / bare_s[0];
  const double bare_acrobot = static_cast<double>(steps) / bare_s[1];
  const double free_rate = step_count / loop_s[0], ddfc_rate = step_count / loop_s[1];
  const double composite_rate = step_count / loop_s[2];
  j["steps_per_second"] = {{"bare_mj_step_gymnast", bare_gymnast},
                           {"bare_mj_step_acrobot", bare_acrobot},
                           {"run_free", free_rate},
                           {"run_ddfc", ddfc_rate},
                           {"run_composite", composite_rate}};
  j["ratio_run_free_to_bare"] = free_rate / bare_gymnast;
  j["ratio_run_ddfc_to_bare"] = ddfc_rate / bare_gymnast;
  j["ratio_run_composite_to_bare"] = composite_rate / bare_acrobot;
  j["target_free_and_ddfc_to_bare"] = ">= 0.95";
  j["target_composite_to_bare"] = ">= 0.9";
}

// linearize on 1 and 2 threads
void bench_linearize(const std::string& models, nlohmann::json& j) {
  std::fprintf(stderr, "bench: linearize, 1 and 2 threads\n");
  const Scenario robot = load_robot(models + "/gymnast-grm1.xml");
  ShootOptions shoot;
  shoot.guess = Eigen::Vector2d(-0.278, 4.383);
  const PeriodicOrbit orbit = find_symmetric_orbit(robot.model.get(), robot.chain, 7.483, shoot);
  LinearizeOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Section section = robot.section();
  const std::vector<double> t = best_interleaved(
      5, {[&] { linearize_poincare_map(robot.model.get(), section, orbit.x0, one); },
          [&] { linearize_poincare_map(robot.model.get(), section, orbit.x0, two); }});
  j["linearize_seconds"] = {{"threads_1", t[0]}, {"threads_2", t[1]}};
  j["ratio_linearize_parallel_to_serial"] = t[1] / t[0];
  j["target_linearize"] = "<= 0.6";
}

// a sweep of 8 free runs on 1 and 2 threads
void bench_sweep(const std::string& models, nlohmann::json& j) {
  std::fprintf(stderr, "bench: sweep of 8 free runs, 1 and 2 threads\n");
  SweepOptions sweep1;
  sweep1.axes = {parse_axis("initial.qvel.0=7:8:8")};
  sweep1.overrides = {"run.duration=10"};
  sweep1.threads = 1;
  SweepOptions sweep2 = sweep1;
  sweep2.threads = 2;
  const std::string scenario = models + "/scenarios/free-grm1-case1.xml";
  const std::vector<double> t = best_interleaved(
      3, {[&] { run_sweep(scenario, sweep1); }, [&] { run_sweep(scenario, sweep2); }});
  j["sweep_runs_per_second"] = {{"threads_1", 8 / t[0]}, {"threads_2", 8 / t[1]}};
  j["ratio_sweep_2_to_1_threads"] = t[0] / t[1];
  j["target_sweep"] = ">= 1.8";
}

// ddfc.design = auto on GRM-I case I as it is (ddfc.auto_horizon, a thread per core, trials
// that stop when captured or escaped, runs shared across epsilon) against the way it was made
// before, through the same code: one thread, trials as long as the run (run.duration), each
// until step_norm < 1e-8 once, no escape, every run made
void bench_auto_design(const std::string& models, nlohmann::json& j) {
  std::fprintf(stderr, "bench: ddfc auto design (GRM-I case I), now and sequential full-horizon\n");
  const Scenario sc =
      load_scenario(models + "/scenarios/ddfc-grm1-case1.xml", {"ddfc.design=auto"});
  const DdfcSettings now =
      read_ddfc_settings(sc.params, sc.initial_qvel()[0], sc.model->opt.timestep);
  const DdfcTrial trial{sc.initial_qpos(), sc.initial_qvel()};
  DdfcSettings before = now;
  before.auto_horizon = sc.settings().duration;
  before.auto_threads = 1;
  DdfcTrial full = trial;
  full.capture_tol = 1e-8;
  full.capture_sections = 1;
  full.escape_sections = 0;
  full.reuse_runs = false;
  const auto design = [&sc](const DdfcSettings& s, const DdfcTrial& t) {
    design_ddfc_auto(sc.model.get(), sc.chain, sc.section(), s, t);
  };
  // two rounds: the old way takes tens of seconds
  const std::vector<double> t =
      best_interleaved(2, {[&] { design(now, trial); }, [&] { design(before, full); }});
  j["auto_design_seconds"] = {{"now", t[0]}, {"sequential_full_horizon", t[1]}};
  j["ratio_auto_design_to_sequential_full_horizon"] = t[0] / t[1];
  j["target_auto_design_seconds"] = "<= 3";
}

}  // namespace

Command add_bench(CLI::App& app) {
  auto duration = std::make_shared<double>(20);
  CLI::App* c = app.add_subcommand("bench", "speed ratios measured in one run, printed as JSON");
  c->add_option("--duration", *duration, "simulated seconds per loop measurement")
      ->capture_default_str();
  auto run = [duration] {
    // long enough for a rate (1000 steps of 1 ms), short enough to finish
    if (!(*duration >= 1 && *duration <= 3600))
      throw std::invalid_argument(
          fmt::format("--duration = {:g} is outside [1, 3600] [s]", *duration));
    const std::string models = shipped_path("models");
    nlohmann::json j;
    bench_loops(models, *duration, j);
    bench_linearize(models, j);
    bench_sweep(models, j);
    bench_auto_design(models, j);
    j["cores"] = resolve_threads(0);
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
