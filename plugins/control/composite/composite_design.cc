#include "plugins/control/composite/composite_design.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "plugins/base/field_error.h"
#include "plugins/control/composite/composite_internal.h"

namespace gymsim {
namespace {

constexpr double kJacobianStep = 1e-6;

// d map / d (q, qd) at the target at rest, by central differences of step kJacobianStep
template <class Map>
Eigen::MatrixXd jacobian_at_rest(const Map& map, const CompositeTarget& target) {
  const Eigen::Index n = target.q.size();
  Eigen::VectorXd x0(2 * n);
  x0 << target.q, Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd J(2 * n, 2 * n);
  for (Eigen::Index j = 0; j < 2 * n; ++j) {
    Eigen::VectorXd a = x0, b = x0;
    a[j] += kJacobianStep;
    b[j] -= kJacobianStep;
    J.col(j) = (map(a) - map(b)) / (2 * kJacobianStep);
  }
  return J;
}

}  // namespace

Eigen::VectorXd angle_error(const Eigen::VectorXd& q, const Eigen::VectorXd& target) {
  Eigen::VectorXd e(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) e[i] = std::remainder(q[i] - target[i], 2 * M_PI);
  return e;
}

std::vector<Eigen::VectorXd> CompositeSettings::joint_targets(int n) const {
  if (n < 2) throw std::invalid_argument("composite control needs a chain of at least 2 links");
  const Eigen::Index size = targets.size(), per = n - 1;
  if (size % per != 0) {
    throw FieldError("targets", fmt::format("needs q2..q{} of each target: a multiple of {} "
                                            "values, got {}",
                                            n, per, size));
  }
  std::vector<Eigen::VectorXd> out;
  for (Eigen::Index i = 0; i < size; i += per) out.push_back(targets.segment(i, per));
  return out;
}

void CompositeSettings::validate(int n) const {
  joint_targets(n);
  law.validate(n);
}

CompositeScale composite_scale(CompositeCoordinates& coords) {
  const int n = coords.n();
  const Eigen::VectorXd q = coords.balanced_posture(Eigen::VectorXd::Zero(n - 1));
  const CompositeValues v = coords.evaluate(q, Eigen::VectorXd::Zero(n));
  // dG1/dq1 = -g M c upright (V = g M c cos q1 about the top)
  return {-v.dG1[0] / v.M(0, 0), v.M(0, 0)};
}

void scale_composite_gains(const CompositeScale& s, bool theta, bool k, bool k_slow,
                           CompositeParams& law) {
  constexpr double kAcrobotOmega2 = 9.81 * 2 * 1.5 / 5, kAcrobotD11 = 5;
  const double lambda = std::sqrt(s.omega2 / kAcrobotOmega2);
  if (theta) law.theta = 3 * lambda;
  if (k) law.k = Eigen::Vector4d(200 * std::pow(lambda, 4) * s.d11 / kAcrobotD11, 6, 12, 8);
  if (k_slow) law.k_slow = Eigen::Vector2d(lambda * lambda, 2 * lambda);
}

CompositeTarget make_composite_target(CompositeCoordinates& coords, const CompositeParams& law,
                                      const Eigen::VectorXd& joint_angles) {
  CompositeTarget t;
  t.q = coords.balanced_posture(joint_angles);
  t.p = coords.p(t.q, law.center);
  const CompositeValues v = coords.evaluate(t.q, Eigen::VectorXd::Zero(coords.n()));
  t.sigma_d = v.sigma_d;
  t.damping = coords.pivot_damping();
  if (t.damping > 0) {
    // dq1 from (xi1, xi3) near the target, the slow joints held: xi1 = dq1 + (d1c/d11) dqc,
    // xi3 = -(dG~1/dq1) dq1 - (dG~1/dqc) dqc
    const int c = law.center;
    const double r = v.M(0, c) / v.M(0, 0);
    const double g1 = v.dG1[0] + coords.pivot_stiffness(), gc = v.dG1[c];
    const double det = r * g1 - gc;
    if (det == 0) throw std::invalid_argument("composite: the target is a singular point");
    t.w_gain = composite_placed_gain(law, v.M(0, 0), t.damping, -gc / det, -r / det);
  }
  return t;
}

CompositeInputs composite_inputs(CompositeCoordinates& coords, int center,
                                 const CompositeTarget& target, const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& qd, CompositeValues* values,
                                 const mjData* stages) {
  CompositeInputs in;
  // q1 and the slow joints are compared with the target modulo 2 pi; the centre joint is not:
  // p is not 2 pi-periodic in q_c (the integral of d1c/d11 over a turn is not a multiple of
  // 2 pi), so wrapping it would make xi1 jump where q_c passes q_c* + pi, which the Acrobot's
  // transient from (0.4, 2.0) does
  in.q_err = angle_error(q, target.q);
  in.q_err[center] = q[center] - target.q[center];
  const Eigen::VectorXd qw = target.q + in.q_err;  // the copy of q the law works with
  CompositeValues v =
      stages ? coords.evaluate(*stages, qw, center) : coords.evaluate(qw, qd, center);
  // xi2 = sigma_b = sigma + b1 (q1 - q1*) on a damped pivot (CompositeCoordinates)
  const double sigma = target.damping > 0 ? v.sigma + target.damping * in.q_err[0] : v.sigma;
  in.xi = Eigen::Vector4d(v.p - target.p, sigma, v.sigma_d - target.sigma_d, v.sigma_dd);
  in.w_gain = target.w_gain;
  in.qd = qd;
  in.h_scale = coords.h_scale();
  if (values) {
    in.M = v.M;
    in.bias = v.bias;
    in.h = v.h;
    *values = std::move(v);
  } else {  // the run loop's case: no copies
    in.M = std::move(v.M);
    in.bias = std::move(v.bias);
    in.h = std::move(v.h);
  }
  return in;
}

Eigen::VectorXd composite_qdd(const CompositeValues& v, const Eigen::VectorXd& tau) {
  Eigen::VectorXd f = -v.bias;
  f.tail(tau.size()) += tau;
  return v.M.ldlt().solve(f);
}

namespace internal {

Eigen::MatrixXd composite_closed_loop_jacobian(
    CompositeCoordinates& coords, const CompositeParams& params, const CompositeTarget& target,
    const std::function<void(CompositeInputs&)>& xi_map) {
  const int n = coords.n();
  CompositeParams p = params;
  p.u_max = 0;
  auto field = [&](const Eigen::VectorXd& x) {
    CompositeValues v;
    CompositeInputs in = composite_inputs(coords, p.center, target, x.head(n), x.tail(n), &v);
    if (xi_map) xi_map(in);
    const CompositeOutput out = composite_step(p, in);
    if (out.singular) throw std::invalid_argument("composite: the target is a singular point");
    Eigen::VectorXd f(2 * n);
    f << x.tail(n), composite_qdd(v, out.tau);
    return f;
  };
  return jacobian_at_rest(field, target);
}

}  // namespace internal

Eigen::MatrixXd composite_closed_loop_jacobian(CompositeCoordinates& coords,
                                               const CompositeParams& params,
                                               const CompositeTarget& target) {
  return internal::composite_closed_loop_jacobian(coords, params, target, {});
}

Eigen::VectorXcd composite_sampled_poles(const mjModel* m, CompositeCoordinates& coords,
                                         const CompositeParams& params,
                                         const CompositeTarget& target) {
  const int n = coords.n();
  CompositeParams p = params;
  p.u_max = 0;
  Section none;
  none.enabled = false;
  Simulator sim(m, none);
  auto step = [&](const Eigen::VectorXd& x) {
    sim.set_state(0, x.head(n), x.tail(n));
    const mjData* stages = sim.begin_step();
    if (!stages) throw std::invalid_argument("composite: " + sim.divergence());
    const CompositeInputs in =
        composite_inputs(coords, p.center, target, x.head(n), x.tail(n), nullptr, stages);
    const CompositeOutput out = composite_step(p, in);
    if (out.singular) throw std::invalid_argument("composite: the target is a singular point");
    sim.set_torque(out.tau);
    if (sim.step() == StepStatus::diverged)
      throw std::invalid_argument("composite: " + sim.divergence());
    Eigen::VectorXd next(2 * n);
    next << sim.qpos(), sim.qvel();
    return next;
  };
  const Eigen::MatrixXd J = jacobian_at_rest(step, target);
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
  Eigen::VectorXcd s(mu.size());
  for (Eigen::Index i = 0; i < mu.size(); ++i) s[i] = std::log(mu[i]) / sim.timestep();
  return s;
}

size_t CompositeDesign::stage_at(double t) const {
  if (stages.size() <= 1 || !(t >= 0)) return 0;
  const double k = std::floor(t / settings.hold + 1e-9);
  return std::min(stages.size() - 1, static_cast<size_t>(std::max(0.0, k)));
}

CompositeDesign design_composite(const mjModel* m, CompositeCoordinates& coords,
                                 const CompositeSettings& settings) {
  const int n = coords.n();
  settings.validate(n);
  CompositeDesign d;
  d.settings = settings;
  d.timestep = m->opt.timestep;
  std::vector<Eigen::VectorXd> joints = settings.joint_targets(n);
  if (joints.empty()) joints.push_back(Eigen::VectorXd::Zero(n - 1));
  for (const Eigen::VectorXd& j : joints) {
    CompositeStage stage;
    stage.target = make_composite_target(coords, settings.law, j);
    // the linearised closed loop at the target must be stable
    const Eigen::MatrixXd J = composite_closed_loop_jacobian(coords, settings.law, stage.target);
    stage.linearized = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
    const double d11 = coords.evaluate(stage.target.q, Eigen::VectorXd::Zero(n)).M(0, 0);
    stage.predicted = composite_predicted_poles(settings.law, n, d11);
    stage.sampled = composite_sampled_poles(m, coords, settings.law, stage.target);
    const double worst = stage.sampled.real().maxCoeff();
    if (!(worst < 0)) {
      throw FieldError(
          "theta",
          fmt::format(
              "and `k` give a closed loop that, linearised at the target ({}), is not "
              "stable (largest real part {:.4g} /s, the law held over {:.4g} s steps); "
              "increase `theta` or lower K1 of `k` (Theorem 1 needs theta^4 K2 (K3 K4 - K2) > K4^2 "
              "K1/d11, d11 = {:.4g}), or shorten the model's timestep",
              fmt::join(stage.target.q, ", "), worst, m->opt.timestep, d11));
    }
    d.stages.push_back(std::move(stage));
  }
  return d;
}

}  // namespace gymsim
