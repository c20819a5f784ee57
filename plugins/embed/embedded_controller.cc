// gymsim::EmbeddedController (plugins/embed/include/gymsim/embed.h): a scenario's controller in a
// program's own mj_step loop. The program's steps are watched, not taken: a scratch Simulator set
// to the program's state computes what a step law reads (MuJoCo's position and velocity stages)
// and, when the section joint passed the section between two calls, replays that one step to locate
// the crossing as the closed loop does (sim/simulator.h).
#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

#include "gymsim/embed.h"
#include "plugins/base/json_output.h"
#include "plugins/mujoco/control_binding.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/settle_clock.h"

namespace gymsim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTwoPi = 2 * M_PI;

double largest(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }
}  // namespace

const char* version() { return GYMSIM_VERSION; }

struct EmbeddedController::Impl {
  Impl(Scenario s, const mjModel* host)
      : scenario(std::move(s)),
        host_model(host),
        section(scenario.section()),
        settings(scenario.settings()),
        scratch(scenario.model.get(), section, Crossings::observe),
        settle{settings.converge_tol} {}

  void control(const mjModel* m, mjData* d);
  bool crossed_since_last(double q_now) const;
  void at_crossing(const Crossing& x, double q_now);
  Eigen::VectorXd command(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  // the run's result for the steps seen so far; the energy at the end costs a MuJoCo pass
  RunResult result(bool energy);
  bool converged();
  // q with the section joint's turns taken out, as a run's qpos() shows it
  Eigen::VectorXd reduced(const Eigen::VectorXd& q) const {
    Eigen::VectorXd r = q;
    r[section.joint] -= kTwoPi * static_cast<double>(shift);
    return r;
  }
  void trampoline(mjData* d);

  Scenario scenario;  // with a copy of the program's model
  Controller controller;
  const mjModel* host_model;  // for install()
  Section section;
  ClosedLoopSettings settings;
  Simulator scratch;

  // the program's last step start, in MuJoCo's coordinates, and the torque held over it
  bool started = false;
  double t_prev = 0;
  Eigen::VectorXd q_prev, qd_prev, tau_prev;
  long shift = 0;  // 2 pi turns taken out of the section joint, as a run's qpos() shows it
  // the section law's pulse: its input and the steps it is still held for
  Eigen::VectorXd pulse_u;
  long pulse_steps = 0;

  RunResult tally;  // what a run's result would hold so far
  Eigen::VectorXd previous_section;
  SettleClock settle;
  StepCommand step_command;
  std::string stop;

  // install(): the callback's step detection (one control() per step, the RK4 stages kept)
  std::unique_ptr<ControlBinding> binding;
  double t_start = kNaN;
  Eigen::VectorXd x_start;
  int stages_left = 0;
};

EmbeddedController EmbeddedController::from_scenario(const std::string& scenario,
                                                     const mjModel* model,
                                                     const std::vector<std::string>& overrides) {
  if (!model) throw std::invalid_argument("EmbeddedController: the model is null");
  Scenario s = load_scenario(scenario, overrides);
  adopt_model(s, model);
  auto impl = std::make_unique<Impl>(std::move(s), model);
  impl->controller = make_controller(impl->scenario);
  impl->tally.controller_name = impl->controller.name();
  const ControlLaw law = impl->controller.law();
  auto* section_law = std::get_if<SectionLaw*>(&law);
  if (RunObserver* o = impl->controller.summary())
    o->begin(section_law ? (*section_law)->log_names() : std::vector<std::string>{});
  return EmbeddedController(std::move(impl));
}

EmbeddedController::EmbeddedController(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
EmbeddedController::EmbeddedController(EmbeddedController&&) noexcept = default;
EmbeddedController& EmbeddedController::operator=(EmbeddedController&&) noexcept = default;
EmbeddedController::~EmbeddedController() = default;

void EmbeddedController::set_initial_state(const mjModel* m, mjData* d) const {
  const Eigen::VectorXd q = impl_->scenario.initial_qpos(), qd = impl_->scenario.initial_qvel();
  if (m->nq != q.size() || m->nv != qd.size())
    throw std::invalid_argument(fmt::format(
        "EmbeddedController: the model has {}+{} coordinates, the scenario's start {}+{}", m->nq,
        m->nv, q.size(), qd.size()));
  mj_resetData(m, d);
  Eigen::Map<Eigen::VectorXd>(d->qpos, m->nq) = q;
  Eigen::Map<Eigen::VectorXd>(d->qvel, m->nv) = qd;
  mj_forward(m, d);
}

void EmbeddedController::control(const mjModel* m, mjData* d) { impl_->control(m, d); }

bool EmbeddedController::converged() const { return impl_->converged(); }
double EmbeddedController::step_norm() const { return impl_->tally.step_norm; }
long EmbeddedController::sections() const { return impl_->tally.sections; }
const std::string& EmbeddedController::stopped() const { return impl_->stop; }

std::string EmbeddedController::summary_json() const {
  return gymsim::summary_json(impl_->scenario, impl_->result(true)).dump(2);
}

void EmbeddedController::install(mjData* d) {
  if (!d) throw std::invalid_argument("EmbeddedController::install: the data is null");
  uninstall();
  Impl* impl = impl_.get();
  impl->binding = std::make_unique<ControlBinding>(
      d, [impl, d](double, const mjtNum*, const mjtNum*, mjtNum*) { impl->trampoline(d); });
  impl->t_start = kNaN;
}

void EmbeddedController::uninstall() {
  if (!impl_) return;
  impl_->binding.reset();
}

// Called at every stage MuJoCo computes controls: a step's first call is its start (control()
// then), the RK4 stages after it (times in (t, t + h]) keep ctrl, and a repeated call at the
// same start (a viewer's mj_forward) keeps it too.
void EmbeddedController::Impl::trampoline(mjData* d) {
  const mjModel* m = host_model;
  const double h = m->opt.timestep;
  if (stages_left > 0 && d->time > t_start && d->time <= t_start + h * (1 + 1e-9)) {
    --stages_left;
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> q(d->qpos, m->nq), qd(d->qvel, m->nv);
  if (d->time == t_start && q == x_start.head(m->nq) && qd == x_start.tail(m->nv)) return;
  try {  // no exception may unwind through MuJoCo's C frames
    control(m, d);
  } catch (const std::exception& e) {
    stop = e.what();
    tally.status = RunStatus::stopped;
    tally.message = stop;
    std::fill(d->ctrl, d->ctrl + m->nu, 0.0);
  }
  t_start = d->time;
  x_start.resize(m->nq + m->nv);
  x_start << q, qd;
  stages_left = m->opt.integrator == mjINT_RK4 ? 3 : 0;
}

void EmbeddedController::Impl::control(const mjModel* m, mjData* d) {
  const mjModel* own = scenario.model.get();
  if (m->nq != own->nq || m->nv != own->nv || m->nu != own->nu)
    throw std::invalid_argument(fmt::format(
        "EmbeddedController::control: the model has nq={} nv={} nu={}, the design's {} {} {}",
        m->nq, m->nv, m->nu, own->nq, own->nv, own->nu));
  const Eigen::Map<const Eigen::VectorXd> q(d->qpos, m->nq), qd(d->qvel, m->nv);
  if (!std::isfinite(d->time) || !q.allFinite() || !qd.allFinite())
    throw std::invalid_argument("EmbeddedController::control: the state has a non-finite entry");
  if (!started || d->time < t_prev) {  // the first call, or the program reset its data
    started = true;
    shift = 0;
    previous_section.resize(0);
    pulse_steps = 0;
    scratch.set_state(d->time, q, qd);
    if (tally.steps == 0) tally.energy_start = scratch.energy();
  } else if (d->time > t_prev && crossed_since_last(q[section.joint])) {
    scratch.set_state(t_prev, reduced(q_prev), qd_prev);
    scratch.set_torque(tau_prev);
    if (scratch.step() == StepStatus::crossed)
      at_crossing(scratch.last_crossing(), q[section.joint]);
  }
  const Eigen::VectorXd tau = command(d->time, q, qd);
  scratch.set_torque(tau);
  Eigen::Map<Eigen::VectorXd>(d->ctrl, m->nu) = scratch.held_ctrl();
  tally.max_abs_u_commanded = std::max(tally.max_abs_u_commanded, largest(tau));
  tally.max_abs_u = std::max(tally.max_abs_u, largest(scratch.torque()));
  if (scratch.saturates()) ++tally.saturated_steps;
  ++tally.steps;
  t_prev = d->time;
  q_prev = q;
  qd_prev = qd;
  tau_prev = tau;
  tally.t_end = d->time;
  tally.final_state.resize(m->nq + m->nv);
  tally.final_state << reduced(q), qd;
}

// the section joint passed level + 2 pi k (some k) in the section's direction since the last
// call, by the endpoints (the replay of the step then locates it, or finds it did not)
bool EmbeddedController::Impl::crossed_since_last(double q_now) const {
  if (!section.enabled) return false;
  const double before = std::floor((q_prev[section.joint] - section.level) / kTwoPi);
  const double after = std::floor((q_now - section.level) / kTwoPi);
  return section.direction > 0 ? after > before : after < before;
}

// the section law's update at a located crossing (as the closed loop's, sim/closed_loop.cc),
// its pulse held from the next step for its length in whole steps
void EmbeddedController::Impl::at_crossing(const Crossing& x, double q_now) {
  shift = std::lround((q_now - section.level) / kTwoPi);
  SectionRecord rec = section_record(++tally.sections, x, previous_section);
  tally.revolutions = shift;
  tally.step_norm = rec.step_norm;
  tally.fixed_point = previous_section;
  settle.sample(rec.t, rec.step_norm);
  tally.t_converged = settle.settled() ? settle.since : -1;
  pulse_steps = 0;
  const ControlLaw current = controller.law();
  if (auto* law = std::get_if<SectionLaw*>(&current)) {
    Pulse pulse = (*law)->at_section(rec.k, x);
    if (pulse.duration > 0 && largest(pulse.u) > 0) {
      const double steps = pulse.duration / scenario.model->opt.timestep;
      pulse_steps = std::isfinite(steps) ? std::max(1L, std::lround(steps)) : LONG_MAX;
      pulse_u = pulse.u;
      rec.u = pulse.u;
    } else {
      rec.u.setZero(scratch.actuation().size());
    }
    rec.active = pulse.active;
    rec.saturated = pulse.saturated;
    rec.log = std::move(pulse.log);
  }
  if (RunObserver* o = controller.summary()) o->section(rec);
}

// the torque for the step that starts now: a held pulse, else the step law (the controller's
// own, or the section law's between crossings), else zero
Eigen::VectorXd EmbeddedController::Impl::command(double t, const Eigen::VectorXd& q,
                                                  const Eigen::VectorXd& qd) {
  const int nu = scratch.actuation().size();
  if (pulse_steps > 0) {
    if (pulse_steps != LONG_MAX) --pulse_steps;
    return pulse_u;
  }
  StepLaw* law = nullptr;
  const ControlLaw current = controller.law();
  if (auto* step_law = std::get_if<StepLaw*>(&current)) law = *step_law;
  if (auto* section_law = std::get_if<SectionLaw*>(&current))
    law = (*section_law)->between_crossings();
  if (!law || !stop.empty()) return Eigen::VectorXd::Zero(nu);
  scratch.set_state(t, reduced(q), qd);
  const mjData* stages = scratch.begin_step();
  if (!stages) {
    stop = scratch.divergence();
    tally.status = RunStatus::diverged;
    tally.message = stop;
    return Eigen::VectorXd::Zero(nu);
  }
  const StepState state{t, scratch.qpos(), scratch.qvel(), *stages};
  law->at_step(state, step_command);
  if (RunObserver* o = controller.summary()) o->law_output(state, step_command);
  if (!step_command.stop.empty()) {
    stop = step_command.stop;
    tally.status = RunStatus::stopped;
    tally.message = stop;
    return Eigen::VectorXd::Zero(nu);
  }
  return step_command.u;
}

// completed by the controller's report, as a run's end completes it
RunResult EmbeddedController::Impl::result(bool energy) {
  RunResult r = tally;
  if (started && energy) {
    scratch.set_state(t_prev, reduced(q_prev), qd_prev);
    r.energy_end = scratch.energy();
  }
  r.notes = scenario.notes;
  r.converged = r.status == RunStatus::ok && std::isfinite(r.step_norm) &&
                r.step_norm < settings.converge_tol;
  if (r.final_state.size() == 0) {
    r.final_state.resize(scenario.model->nq + scenario.model->nv);
    r.final_state << scenario.initial_qpos(), scenario.initial_qvel();
  }
  if (RunObserver* o = controller.summary()) o->end(r);
  return r;
}

// Cheap enough for a program to ask before every step: a section law's criterion is the step
// norm's, from the tally; a step law's own (the upright law's) needs its report.
bool EmbeddedController::Impl::converged() {
  if (controller.acts_at_sections() || !controller.has_law())
    return tally.status == RunStatus::ok && tally.step_norm < settings.converge_tol;
  return result(false).converged;
}

}  // namespace gymsim
