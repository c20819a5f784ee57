#include "plugins/analysis/transverse.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/sim/simulator.h"

namespace gymsim {
namespace {

constexpr double kTwoPi = 2 * M_PI;

// the orbit at the start of every step of one revolution from x0 on the section, and the end:
// x*_0..x*_N with q1 unwrapped, and each step's length
void sample(const mjModel* m, const ChainInfo& chain, const PeriodicOrbit& orbit,
            const Interrupt& interrupt, TransverseLinearization& t, std::vector<double>& steps) {
  const int n = chain.n;
  const int direction = orbit.x0[n] > 0 ? 1 : -1;
  Simulator sim(m, Section{0, chain.top_angle, direction});
  sim.set_interrupt(interrupt);
  sim.set_state(0, orbit.x0.head(n), orbit.x0.tail(n));
  const long most = static_cast<long>(2 * orbit.period / m->opt.timestep) + 10;
  for (long i = 0; i <= most; ++i) {
    Eigen::VectorXd x(2 * n);
    x << sim.qpos(), sim.qvel();
    t.x.push_back(x);
    const double t0 = sim.time();
    const StepStatus status = sim.step();
    if (status == StepStatus::diverged) throw std::runtime_error(sim.divergence());
    steps.push_back(sim.time() - t0);
    if (status == StepStatus::crossed) {
      Eigen::VectorXd end(2 * n);
      end << sim.last_crossing().qpos, sim.last_crossing().qvel;
      end[0] += direction * kTwoPi;  // the phase runs on over the revolution
      t.x.push_back(end);
      return;
    }
  }
  throw std::runtime_error(fmt::format(
      "transverse linearization: the orbit from x0 does not come back to the section within "
      "{:g} s",
      2 * orbit.period));
}

// f = dx/dt = (qd, qdd) at x with zero input, MuJoCo's forward dynamics
Eigen::VectorXd flow(const mjModel* m, mjData* d, const Eigen::VectorXd& x) {
  const int n = m->nq;
  Eigen::Map<Eigen::VectorXd>(d->qpos, n) = x.head(n);
  Eigen::Map<Eigen::VectorXd>(d->qvel, n) = x.tail(n);
  mju_zero(d->ctrl, m->nu);
  mj_forward(m, d);
  Eigen::VectorXd f(2 * n);
  f << x.tail(n), Eigen::Map<const Eigen::VectorXd>(d->qacc, n);
  return f;
}

// Pi = S (I - f e_1' / f[0])
Eigen::MatrixXd projection(const Eigen::VectorXd& f) {
  const Eigen::Index dim = f.size();
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(dim, dim);
  P.col(0) -= f / f[0];
  return P.bottomRows(dim - 1);
}

// x after one step of length h from x with the torques u held
Eigen::VectorXd stepped(Simulator& sim, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        double h) {
  const Eigen::Index n = x.size() / 2;
  sim.set_state(0, x.head(n), x.tail(n));
  sim.set_torque(u);
  if (sim.step(h) == StepStatus::diverged) throw std::runtime_error(sim.divergence());
  Eigen::VectorXd out(2 * n);
  out << sim.qpos(), sim.qvel();
  return out;
}

}  // namespace

size_t TransverseLinearization::index(double q1) const {
  const double span = phase.back() - phase.front();  // +-2 pi
  double r = std::fmod((q1 - phase.front()) / span, 1.0);
  if (r < 0) r += 1;
  const double at = phase.front() + r * span;
  // phase is monotonic in the orbit's direction: count the samples at or before `at`
  const auto before = [&](double p) { return span > 0 ? p <= at : p >= at; };
  size_t lo = 0, hi = size();  // phase[lo] is before `at`; the answer is in [lo, hi)
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (before(phase[mid])) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

Eigen::VectorXd TransverseLinearization::error(size_t i, const Eigen::VectorXd& qpos,
                                               const Eigen::VectorXd& qvel) const {
  Eigen::VectorXd dx(2 * n);
  dx << qpos, qvel;
  dx -= x[i];
  dx[0] = std::remainder(dx[0], kTwoPi);
  return project[i] * dx;
}

TransverseLinearization transverse_linearization(const mjModel* m, const ChainInfo& chain,
                                                 const PeriodicOrbit& orbit,
                                                 const Interrupt& interrupt) {
  require_smooth(m, "a transverse linearization");
  const int n = chain.n, nu = n - 1;
  TransverseLinearization t;
  t.n = n;
  std::vector<double> steps;
  sample(m, chain, orbit, interrupt, t, steps);
  const size_t N = steps.size();
  ModelPtr model = copy_model(m);
  DataPtr data = make_data(model.get());
  for (const Eigen::VectorXd& x : t.x) {
    const Eigen::VectorXd f = flow(model.get(), data.get(), x);
    if (!(std::abs(f[0]) > 1e-3)) {
      throw std::runtime_error(fmt::format(
          "transverse linearization: qd1 = {:.3g} rad/s at q1 = {:.4f} on the orbit: q1 does not "
          "move monotonically over the revolution, so it cannot be the phase",
          f[0], x[0]));
    }
    t.phase.push_back(x[0]);
    t.project.push_back(projection(f));
  }
  Section none;
  none.enabled = false;
  Simulator sim(m, none);
  sim.set_interrupt(interrupt);
  const Eigen::Index dim = 2 * n;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(dim, dim - 1);
  E.bottomRows(dim - 1).setIdentity();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nu);
  for (size_t i = 0; i < N; ++i) {
    const Eigen::VectorXd& x = t.x[i];
    // central differences, steps as linearize.h's: 1e-6 relative for a state, 1e-3 N m for an
    // input (a step's response to a torque is linear to ~1e-9 there)
    Eigen::MatrixXd Phi(dim, dim), Gamma(dim, nu);
    for (Eigen::Index c = 0; c < dim; ++c) {
      const double h = 1e-6 * std::max(1.0, std::abs(x[c]));
      Eigen::VectorXd xp = x, xm = x;
      xp[c] += h;
      xm[c] -= h;
      Phi.col(c) = (stepped(sim, xp, zero, steps[i]) - stepped(sim, xm, zero, steps[i])) / (2 * h);
    }
    for (Eigen::Index c = 0; c < nu; ++c) {
      Eigen::VectorXd up = zero, um = zero;
      up[c] = 1e-3;
      um[c] = -1e-3;
      Gamma.col(c) = (stepped(sim, x, up, steps[i]) - stepped(sim, x, um, steps[i])) / 2e-3;
    }
    t.A.push_back(t.project[i + 1] * Phi * E);
    t.B.push_back(t.project[i + 1] * Gamma);
  }
  return t;
}

}  // namespace gymsim
