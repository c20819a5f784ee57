#include "plugins/analysis/lyapunov.h"

#include <fmt/format.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "plugins/analysis/linearize.h"
#include "plugins/base/field_error.h"
#include "plugins/base/json_output.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

LyapunovAccumulator::LyapunovAccumulator(int dimension)
    : Q_(Eigen::MatrixXd::Identity(dimension, dimension)), sums_(Eigen::VectorXd::Zero(dimension)) {
  if (dimension < 1) throw std::invalid_argument("LyapunovAccumulator: dimension must be >= 1");
}

void LyapunovAccumulator::add(const Eigen::MatrixXd& J, double dt) {
  if (J.rows() != Q_.rows() || J.cols() != Q_.rows())
    throw std::invalid_argument("LyapunovAccumulator: J has the wrong size");
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(J * Q_);
  Eigen::MatrixXd Q = qr.householderQ();
  const Eigen::MatrixXd R = qr.matrixQR().triangularView<Eigen::Upper>();
  for (Eigen::Index j = 0; j < R.rows(); ++j) {
    sums_[j] += std::log(std::abs(R(j, j)));
    // keep R's diagonal positive so that Q is continuous from step to step
    if (R(j, j) < 0) Q.col(j) *= -1;
  }
  Q_ = Q;
  elapsed_ += dt;
}

Eigen::VectorXd LyapunovAccumulator::spectrum() const {
  return elapsed_ > 0 ? Eigen::VectorXd(sums_ / elapsed_) : sums_;
}

void LyapunovOptions::validate() const {
  // the cap of a run's duration: beyond it a call would run for days
  constexpr double kMaxTime = 1e7;
  if (!(duration > 0) || !(duration <= kMaxTime))
    throw FieldError("duration", "must be in (0, 1e7] s");
  if (!(transient >= 0) || !(transient <= kMaxTime))
    throw FieldError("transient", "must be in [0, 1e7] s");
  if (!(history_every > 0)) throw FieldError("history_every", "must be > 0");
}

namespace {
Eigen::VectorXd sorted_descending(Eigen::VectorXd v) {
  std::sort(v.data(), v.data() + v.size(), std::greater<>());
  return v;
}
}  // namespace

LyapunovResult lyapunov_spectrum(const mjModel* m, const Eigen::VectorXd& qpos,
                                 const Eigen::VectorXd& qvel, const LyapunovOptions& opt,
                                 const Interrupt& interrupt) {
  opt.validate();
  const int n = m->nq;
  Section none;
  none.enabled = false;
  Simulator sim(m, none);
  sim.set_interrupt(interrupt);
  sim.set_state(0, qpos, qvel);
  ModelPtr fd_model = copy_model(m);
  DataPtr fd_data = make_data(fd_model.get());
  LyapunovAccumulator acc(2 * n);
  LyapunovResult r;
  double next_history = opt.transient + opt.history_every;
  const double end = opt.transient + opt.duration;
  while (sim.time() < end) {
    if (sim.step(sim.time() < opt.transient ? opt.transient : end) == StepStatus::diverged) {
      r.status = RunStatus::diverged;
      r.spectrum = Eigen::VectorXd::Constant(2 * n, std::numeric_limits<double>::quiet_NaN());
      return r;
    }
    if (sim.time() <= opt.transient) continue;
    const Simulator::StepRecord s = sim.last_step();
    acc.add(step_transition_jacobian(fd_model.get(), fd_data.get(), s.qpos0, s.qvel0, s.h), s.h);
    if (sim.time() >= next_history - 1e-12) {
      r.history_t.push_back(sim.time() - opt.transient);
      r.history.push_back(sorted_descending(acc.spectrum()));
      next_history += opt.history_every;
    }
  }
  r.spectrum = sorted_descending(acc.spectrum());
  r.elapsed = acc.elapsed();
  return r;
}

void check_state(const mjModel* m, const Eigen::VectorXd& x) {
  if (x.size() != 2 * m->nq)
    throw FieldError("state", fmt::format("needs {} values (q, qd), got {}", 2 * m->nq, x.size()));
  // beyond mjMAXVAL MuJoCo calls a state diverged: as the scenarios' initial.* refuse it
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!(std::abs(x[i]) <= mjMAXVAL))
      throw FieldError("state", fmt::format("component {} = {:g} is outside [{:g}, {:g}]", i, x[i],
                                            -mjMAXVAL, mjMAXVAL));
}

LyapunovResult lyapunov_spectrum(const mjModel* m, const Eigen::VectorXd& x,
                                 const LyapunovOptions& options, const Interrupt& interrupt) {
  check_state(m, x);
  const int n = m->nq;
  return lyapunov_spectrum(m, x.head(n), x.tail(n), options, interrupt);
}

nlohmann::json LyapunovResult::to_json() const {
  nlohmann::json j;
  j["spectrum"] = vector_json(spectrum);
  j["per"] = "second";
  j["sum"] = spectrum.sum();
  j["elapsed"] = elapsed;
  j["status"] = to_string(status);
  j["method"] = "QR (Benettin 1980) on per-step transition Jacobians";
  return j;
}

const CommandDoc& lyapunov_doc() {
  static const CommandDoc doc{
      "lyapunov",
      "Lyapunov spectrum of the free motion (QR method), per second",
      {{"model", "the robot (or scenario) MJCF file"},
       {"state", "the initial state q1..qn, qd1..qdn [rad, rad/s]"},
       {"duration", "simulated time accumulated [s]"},
       {"transient", "time run first without accumulating [s]"},
       {"history", "a CSV file for the convergence history (t, lambda_1..)"},
       {"png", "a PNG of the convergence history (needs a history file)"},
       {"history_every", "seconds between rows of the convergence history"}}};
  return doc;
}

}  // namespace gymsim
