#include "plugins/run.h"

#include <chrono>
#include <cmath>

namespace gymsim {

RunResult run_scenario(const Scenario& scenario, RunSink& sink, const Progress& progress) {
  std::unique_ptr<Controller> controller = make_controller(scenario);
  return run_scenario(scenario, *controller, sink, progress);
}

RunResult run_scenario(const Scenario& scenario, Controller& controller, RunSink& sink,
                       const Progress& progress) {
  return run_closed_loop(scenario.model.get(), scenario.section(), scenario.initial_qpos(),
                         scenario.initial_qvel(), controller, ClosedLoopSettings::from(scenario),
                         sink, progress);
}

ClosedLoopSettings ClosedLoopSettings::from(const Scenario& scenario) {
  ClosedLoopSettings settings;
  settings.duration = scenario.params.number("run.duration");
  settings.log_dt = scenario.params.number("run.log_dt");
  settings.converge_tol = scenario.params.number("run.converge_tol");
  return settings;
}

RunResult run_closed_loop(const mjModel* model, const Section& section,
                          const Eigen::VectorXd& qpos0, const Eigen::VectorXd& qvel0,
                          Controller& controller, const ClosedLoopSettings& settings, RunSink& sink,
                          const Progress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  auto last_report = wall_start;
  const double duration = settings.duration;
  const double log_dt = settings.log_dt;
  const double tol = settings.converge_tol;

  Simulator sim(model, section);
  sim.set_state(0.0, qpos0, qvel0);
  const int nu = model->nu;
  sink.begin(controller.log_names());

  RunResult r;
  r.energy_start = sim.energy();
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
  double hold_until = std::numeric_limits<double>::infinity();
  Eigen::VectorXd previous;  // last section state
  double next_log = 0;

  auto log_sample = [&](bool force) {
    if (!force && sim.time() + 1e-12 < next_log) return;
    sink.sample(sim.time(), sim.qpos(), sim.qvel(), u, sim.revolutions());
    next_log = log_dt > 0 ? (std::floor(sim.time() / log_dt + 1e-9) + 1) * log_dt : sim.time();
  };
  log_sample(true);

  const bool watch = sink.wants_steps();
  MotionStep step;  // filled only for a sink that watches every step
  auto largest = [](const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; };

  while (sim.time() < duration) {
    if (controller.samples_every_step()) {  // committed between steps, held over the step
      StepSample sample = sample_step_law(controller, sim);
      if (!sample.status.empty()) {
        r.status = sample.status;
        r.message = sample.message;
        break;
      }
      u = std::move(sample.u);
      r.max_abs_u = std::max(r.max_abs_u, largest(u));
      step.active = largest(u) > 0;
    }
    if (watch) {
      step.t0 = sim.time();
      step.qpos0 = sim.qpos();
      step.qvel0 = sim.qvel();
      step.revolutions0 = sim.revolutions();
      step.u = u;
    }
    const double limit = std::min(duration, hold_until);
    const StepStatus status = sim.step(limit);
    if (status == StepStatus::diverged) {
      r.status = "diverged";
      r.message = sim.divergence();
      break;
    }
    if (watch) {
      step.t1 = sim.time();
      step.qpos1 = sim.qpos();
      step.qvel1 = sim.qvel();
      step.revolutions1 = sim.revolutions();
      step.crossed = status == StepStatus::crossed;
      step.sections = r.sections + (step.crossed ? 1 : 0);
      sink.step(step);
    }
    if (sim.time() >= hold_until) {  // the hold ends exactly here
      u.setZero();
      sim.set_ctrl(u);
      hold_until = std::numeric_limits<double>::infinity();
    }
    if (status == StepStatus::crossed) {
      const Crossing& x = sim.last_crossing();
      SectionRecord rec;
      rec.k = ++r.sections;
      rec.t = x.t;
      rec.qpos = x.qpos;
      rec.qvel = x.qvel;
      Eigen::VectorXd state(x.qpos.size() + x.qvel.size());
      state << x.qpos, x.qvel;
      rec.step_norm =
          previous.size() ? (state - previous).norm() : std::numeric_limits<double>::quiet_NaN();
      previous = state;
      Hold hold = controller.on_section(rec.k, x);
      u = hold.u;
      sim.set_ctrl(u);
      hold_until = hold.until;
      step.active = hold.active;
      if (largest(u) > 0) {
        step.last_hold = u;
        step.last_hold_t = sim.time();
      }
      rec.u = u;
      rec.active = hold.active;
      rec.log = hold.log;
      r.max_abs_u = std::max(r.max_abs_u, largest(u));
      r.step_norm = rec.step_norm;
      if (rec.step_norm < tol) {
        if (!(r.t_converged >= 0)) r.t_converged = rec.t;
      } else {
        r.t_converged = -1;
      }
      r.fixed_point = state;
      sink.section(rec);
      log_sample(true);
      if (settings.stop_when_converged && r.t_converged >= 0) break;
    } else {
      log_sample(false);
    }
    if (progress) {
      const auto now = Clock::now();
      if (now - last_report > std::chrono::seconds(2)) {
        progress(sim.time(), duration, r.sections);
        last_report = now;
      }
    }
  }
  r.t_end = sim.time();
  r.revolutions = sim.revolutions();
  r.energy_end = sim.energy();
  r.converged = r.status == "ok" && std::isfinite(r.step_norm) && r.step_norm < tol;
  if (const std::optional<bool> own = controller.converged(sim.qpos(), sim.qvel())) {
    r.converged = r.status == "ok" && *own;
    const double since = controller.converged_since();
    r.t_converged = r.converged && std::isfinite(since) ? since : -1;
  }
  r.final_state.resize(2 * model->nq);
  r.final_state << sim.qpos(), sim.qvel();
  r.controller = controller.summary();
  r.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return r;
}

nlohmann::json summary_json(const Scenario& scenario, const RunResult& r) {
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  nlohmann::json j;
  j["scenario"] = scenario.name;
  j["model"] = scenario.path;
  j["controller"] = scenario.params.text("controller");
  j["status"] = r.status;
  if (!r.message.empty()) j["message"] = r.message;
  j["duration"] = r.t_end;
  j["sections"] = r.sections;
  j["revolutions"] = r.revolutions;
  j["converged"] = r.converged;
  j["fixed_point"] = r.fixed_point.size()
                         ? nlohmann::json(std::vector<double>(
                               r.fixed_point.data(), r.fixed_point.data() + r.fixed_point.size()))
                         : nlohmann::json(nullptr);
  j["final_state"] =
      std::vector<double>(r.final_state.data(), r.final_state.data() + r.final_state.size());
  j["step_norm"] = num(r.step_norm);
  j["time_to_converge"] =
      r.t_converged >= 0 ? nlohmann::json(r.t_converged) : nlohmann::json(nullptr);
  j["max_abs_u"] = r.max_abs_u;
  j["energy_start"] = r.energy_start;
  j["energy_end"] = r.energy_end;
  j["wall_seconds"] = r.wall_seconds;
  if (!r.controller.empty()) j["controller_summary"] = r.controller;
  j["settings"] = scenario.params.effective();
  return j;
}

}  // namespace gymsim
