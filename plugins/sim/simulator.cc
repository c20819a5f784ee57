#include "plugins/sim/simulator.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "plugins/base/field_error.h"
#include "plugins/sim/run_status.h"

namespace gymsim {
namespace {

constexpr double kTwoPi = 2 * M_PI;
// The located state is accepted when it lies this close past the section
// (a few ulp of pi; the root finder gets there in 2-4 re-integrations).
constexpr double kSectionTolerance = 1e-14;
constexpr int kMaxLocateIterations = 60;

// the copy k of the section (at level + 2 pi k) last passed in direction s:
// floor((q - level) / 2 pi) going up, ceil going down; a state exactly on a
// copy counts as having passed it
long section_index(double q, double level, int s) {
  return s * static_cast<long>(std::floor(s * (q - level) / kTwoPi));
}

int warning_count(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
         d->warning[mjWARN_BADCTRL].number + d->warning[mjWARN_BADQACC].number;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::ok:
      return "ok";
    case RunStatus::diverged:
      return "diverged";
    case RunStatus::stopped:
      return "stopped";
    case RunStatus::escaped:
      return "escaped";
  }
  return "?";
}

void Section::validate(int n) const {
  if (joint < 0 || joint >= n)
    throw FieldError("joint", "must be in [0, " + std::to_string(n - 1) + "]");
  if (!std::isfinite(level)) throw FieldError("level", "must be finite");
  if (direction != 1 && direction != -1) throw FieldError("direction", "must be +1 or -1");
}

Simulator::Simulator(const mjModel* model, const Section& section, Crossings crossings)
    : m_(copy_model(model)),
      d_(make_data(m_.get())),
      section_(section),
      crossings_(crossings),
      dt_(model->opt.timestep),
      actuation_(model),
      ctrl_hold_(Eigen::VectorXd::Zero(model->nu)),
      applied_(Eigen::VectorXd::Zero(actuation_.size())) {
  install_mujoco_handlers();
  // no input yet: zero torque, or where a range excludes zero its nearest (what MuJoCo's clamp
  // of ctrl = 0 applies)
  set_torque(Eigen::VectorXd::Zero(actuation_.size()));
  if (section_.enabled) section_.validate(m_->nq);
  if (m_->nq != m_->nv)
    throw std::invalid_argument("Simulator: the model must have nq == nv (hinges only)");
  // the committed held input at every stage (zero-order hold)
  binding_ = std::make_unique<ControlBinding>(
      d_.get(), [this](double, const mjtNum*, const mjtNum*, mjtNum* ctrl) {
        Eigen::Map<Eigen::VectorXd>(ctrl, m_->nu) = ctrl_hold_;
      });
}

Simulator::~Simulator() = default;

void Simulator::set_state(double t, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) {
  if (qpos.size() != m_->nq || qvel.size() != m_->nv) {
    throw std::invalid_argument("state has " + std::to_string(qpos.size()) + "+" +
                                std::to_string(qvel.size()) + " entries, the model needs " +
                                std::to_string(m_->nq) + "+" + std::to_string(m_->nv));
  }
  if (!std::isfinite(t) || !qpos.allFinite() || !qvel.allFinite()) {
    throw std::invalid_argument("state has a non-finite entry");
  }
  reset_state();
  begun_ = false;
  d_->time = t;
  Eigen::Map<Eigen::VectorXd>(d_->qpos, m_->nq) = qpos;
  Eigen::Map<Eigen::VectorXd>(d_->qvel, m_->nv) = qvel;
  revolutions_ = 0;
  shift_ = 0;
  divergence_.clear();
}

void Simulator::reset_state() {
  mjData* d = d_.get();
  const mjModel* m = m_.get();
  std::memset(d->warning, 0, sizeof d->warning);
  d->pstack = 0;  // a MuJoCo error inside mj_step1 or mj_forward may have left it raised
  d->time = 0;
  mju_copy(d->qpos, m->qpos0, m->nq);
  mju_zero(d->qvel, m->nv);
  mju_zero(d->act, m->na);
  mju_zero(d->ctrl, m->nu);
  mju_zero(d->qacc_warmstart, m->nv);
  mju_zero(d->efc_force, m->njmax);  // the PGS solver's warm start reads the last step's
  mju_zero(d->qfrc_applied, m->nv);
  mju_zero(d->xfrc_applied, 6 * m->nbody);
  mju_zero(d->userdata, m->nuserdata);
  for (int b = 0; b < m->nbody; ++b) {
    const int id = m->body_mocapid[b];
    if (id < 0) continue;
    mju_copy3(d->mocap_pos + 3 * id, m->body_pos + 3 * b);
    mju_copy4(d->mocap_quat + 4 * id, m->body_quat + 4 * b);
  }
}

void Simulator::set_torque(const Eigen::VectorXd& tau) {
  if (tau.size() != actuation_.size())
    throw std::invalid_argument("the input has " + std::to_string(tau.size()) +
                                " joint torques, the model drives " +
                                std::to_string(actuation_.size()) + " joints");
  if (!tau.allFinite()) throw std::invalid_argument("the input has a non-finite entry");
  saturated_ = tau.cwiseMax(actuation_.lower()).cwiseMin(actuation_.upper());
  saturates_ = saturated_ != tau;
  actuation_.to_ctrl(saturated_, ctrl_hold_.data());
  actuation_.applied(m_.get(), ctrl_hold_.data(), applied_);
}

void Simulator::save(Saved& s) const {
  s.t = d_->time;
  s.qpos = Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq);
  s.qvel = qvel();
  s.warmstart = Eigen::Map<const Eigen::VectorXd>(d_->qacc_warmstart, m_->nv);
  s.shift = shift_;
}

void Simulator::restore(const Saved& s) {
  begun_ = false;
  d_->time = s.t;
  Eigen::Map<Eigen::VectorXd>(d_->qpos, m_->nq) = s.qpos;
  Eigen::Map<Eigen::VectorXd>(d_->qvel, m_->nv) = s.qvel;
  Eigen::Map<Eigen::VectorXd>(d_->qacc_warmstart, m_->nv) = s.warmstart;
  shift_ = s.shift;
  refresh_view();
}

// the section joint as the simulator shows it: MuJoCo's, less the 2 pi turns not yet taken out
void Simulator::refresh_view() {
  if (shift_ == 0) return;
  view_ = Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq);
  view_[section_.joint] -= kTwoPi * static_cast<double>(shift_);
}

Eigen::Map<const Eigen::VectorXd> Simulator::qpos() const {
  return {shift_ == 0 ? d_->qpos : view_.data(), m_->nq};
}

Simulator::StepRecord Simulator::last_step() const {
  StepRecord r{pre_.t, last_h_, pre_.qpos, pre_.qvel};
  r.qpos0[section_.joint] -= kTwoPi * static_cast<double>(pre_.shift);
  return r;
}

const mjData* Simulator::begin_step() {
  begun_ = false;
  const int warnings = warning_count(d_.get());
  save(pre_);
  mj_step1(m_.get(), d_.get());
  if (warning_count(d_.get()) != warnings) {  // mj_checkPos / mj_checkVel reset the data
    divergence_ = "the state became too large at t = " + std::to_string(pre_.t) +
                  " (MuJoCo: " + last_mujoco_warning() + ")";
    restore(pre_);
    return nullptr;
  }
  begun_ = true;
  begun_warnings_ = warnings;
  return d_.get();
}

void Simulator::finish_step() {
  // mj_step = checks, mj_forward, checkAcc, integrator; mj_forward = position and velocity
  // stages (mj_step1), the control callback, actuation, acceleration, constraints. mj_step2
  // does the rest but integrates by Euler only, so RK4 is finished here by hand.
  if (mjcb_control) mjcb_control(m_.get(), d_.get());  // the input committed after begin_step
  if (m_->opt.integrator != mjINT_RK4) {
    mj_step2(m_.get(), d_.get());
    return;
  }
  mj_fwdActuation(m_.get(), d_.get());
  mj_fwdAcceleration(m_.get(), d_.get());
  mj_fwdConstraint(m_.get(), d_.get());
  mj_sensorAcc(m_.get(), d_.get());
  mj_checkAcc(m_.get(), d_.get());
  mj_RungeKutta(m_.get(), d_.get(), 4);
}

bool Simulator::advance(double h) {
  const double t0 = d_->time;  // MuJoCo's reset on a bad state sets the time back to 0
  const bool begun = begun_ && h == dt_;
  const int warnings = begun_ ? begun_warnings_ : warning_count(d_.get());
  begun_ = false;
  m_->opt.timestep = h;
  try {
    if (begun) {
      finish_step();
    } else {
      mj_step(m_.get(), d_.get());
    }
  } catch (const MujocoError& e) {
    // MuJoCo stopped inside the step (its error handler throws): the step's scratch stack is
    // given back, and the trajectory ends here as diverged
    m_->opt.timestep = dt_;
    d_->pstack = 0;
    divergence_ = "MuJoCo could not take the step at t = " + std::to_string(t0) + " (" + e.what() +
                  (m_->opt.integrator == mjINT_IMPLICIT
                       ? "; the implicit integrator's matrix M - h df/dqvel is singular at this "
                         "state: shorten the timestep or use RK4)"
                       : ")");
    return false;
  }
  m_->opt.timestep = dt_;
  // MuJoCo resets the data (and warns) when the state or acceleration goes bad
  if (warning_count(d_.get()) != warnings) {
    divergence_ = "the state became non-finite or too large at t = " + std::to_string(t0 + h) +
                  " (MuJoCo: " + last_mujoco_warning() + ")";
    return false;
  }
  if (!Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq).allFinite() || !qvel().allFinite()) {
    divergence_ = "the state became non-finite at t = " + std::to_string(d_->time);
    return false;
  }
  refresh_view();
  return true;
}

StepStatus Simulator::step(double t_limit) {
  if (interrupt_) interrupt_();
  const double h = std::min(dt_, t_limit - d_->time);
  if (!(h > 0))
    throw std::invalid_argument("Simulator::step: t_limit is not after the current time");
  const bool limited = h < dt_;
  if (!begun_) save(pre_);  // begin_step() saved this very state
  last_h_ = h;
  if (!advance(h)) {
    restore(pre_);
    return StepStatus::diverged;
  }
  auto end_on_limit = [&] {
    if (limited) d_->time = t_limit;  // t + (t_limit - t) may miss t_limit by an ulp
    return StepStatus::ok;
  };
  if (!section_.enabled) return end_on_limit();

  const int j = section_.joint;
  const int s = section_.direction;
  const long k_pre = section_index(pre_.qpos[j], section_.level, s);
  const long k = section_index(d_->qpos[j], section_.level, s);
  if (s * (k - k_pre) <= 0) return end_on_limit();
  // the whole step, as MuJoCo took it; the crossing is located from its start, the section
  // joint's turns taken out first (in MuJoCo's coordinate a long run's angle has grown, and
  // its last bit with it: ulp(200 rad) = 3e-14)
  save(post_);
  const double h_whole = h;
  Saved from = pre_;
  from.qpos[j] -= kTwoPi * static_cast<double>(k_pre);
  d_->qpos[j] -= kTwoPi * static_cast<double>(k_pre);  // the step's end, the bracket's far side
  const double target = section_.level + kTwoPi * static_cast<double>(k - k_pre);
  locate(from, h, target);
  if (!divergence_.empty()) return StepStatus::diverged;
  save(located_);
  located_.h = last_h_;
  const double past = s * (d_->qpos[j] - target);
  crossing_.t = d_->time;
  crossing_.qpos = Eigen::Map<const Eigen::VectorXd>(d_->qpos, m_->nq);
  crossing_.qpos[j] = section_.level + s * past;
  crossing_.qvel = qvel();
  crossing_.residual = past;
  // the turns the view takes out: k of MuJoCo's coordinate, of which shift_ already were
  revolutions_ += k - shift_;
  if (crossings_ == Crossings::split) {
    end_step_at_crossing();
  } else {
    restore(post_);
    last_h_ = h_whole;
    shift_ = k;
    refresh_view();
    end_on_limit();
  }
  return StepStatus::crossed;
}

void Simulator::end_step_at_crossing() {
  restore(located_);
  last_h_ = located_.h;
  // reduce the section joint to the level: the crossing is the new origin
  d_->qpos[section_.joint] = crossing_.qpos[section_.joint];
  shift_ = 0;
}

// Finds h* in (0, h] with q_j(pre + h*) on the section: regula falsi to start,
// then Newton with dq_j/dh ~ qvel_j, safeguarded by the bracket (bisection when
// a Newton step leaves it). Ends on the far side of the section (phi >= 0), so the
// next step cannot count the same crossing twice.
void Simulator::locate(const Saved& pre, double h, double target) {
  const int j = section_.joint;
  const int s = section_.direction;
  auto phi_now = [&] { return s * (d_->qpos[j] - target); };
  double lo = 0, hi = h;
  double phi_lo = s * (pre.qpos[j] - target);  // < 0
  double phi_hi = phi_now();                   // >= 0, state at hi is in d_
  save(trial_);                                // best state on the far side so far
  trial_.h = h;
  double x = lo + (hi - lo) * (-phi_lo) / (phi_hi - phi_lo);
  int it = 0;
  for (; it < kMaxLocateIterations && phi_hi > kSectionTolerance; ++it) {
    if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
    restore(pre);
    if (!advance(x)) return;
    const double phi = phi_now();
    if (phi >= 0) {
      hi = x;
      phi_hi = phi;
      save(trial_);
      trial_.h = x;
    } else {
      lo = x;
      phi_lo = phi;
    }
    if (hi - lo <= 4 * std::numeric_limits<double>::epsilon() * h) break;
    const double v = s * d_->qvel[j];
    x = v > 0 ? x - phi / v : 0.5 * (lo + hi);
  }
  restore(trial_);
  last_h_ = trial_.h;
  crossing_.iterations = it;
}

double Simulator::energy() {
  // MuJoCo fills d->energy only with the energy flag on; set it just for this call
  const int flags = m_->opt.enableflags;
  m_->opt.enableflags |= mjENBL_ENERGY;
  begun_ = false;
  mj_forward(m_.get(), d_.get());
  m_->opt.enableflags = flags;
  return d_->energy[0] + d_->energy[1];
}

}  // namespace gymsim
