#include "plugins/composite_controller.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "plugins/json_output.h"

namespace gymsim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kConvergeTol = 1e-2;  // issue 5: |q - q*|, |qd| below this at the end
constexpr double kFineTol = 1e-6;      // DESIGN.md item 5's tolerance, reported as a settle time
constexpr double kJacobianStep = 1e-6;

nlohmann::json vec_json(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

Eigen::VectorXd wrapped(const Eigen::VectorXd& q, const Eigen::VectorXd& target) {
  Eigen::VectorXd e(q.size());
  for (Eigen::Index i = 0; i < q.size(); ++i) e[i] = std::remainder(q[i] - target[i], 2 * M_PI);
  return e;
}

// the first sample after which err stayed below tol (NaN while it is not below)
struct SettleClock {
  double tol;
  double since = kNaN;
  void sample(double t, double err) {
    if (!(err < tol)) {
      since = kNaN;
    } else if (!std::isfinite(since)) {
      since = t;
    }
  }
};

}  // namespace

CompositeSettings CompositeSettings::from(const Scenario& sc) {
  const Parameters& p = sc.params;
  const int n = sc.chain.n;
  CompositeSettings s;
  s.law.theta = p.number("composite.theta");
  const std::vector<double>& k = p.vector("composite.k");
  s.law.k = Eigen::Vector4d(k[0], k[1], k[2], k[3]);
  s.law.center = p.integer("composite.center_joint");
  const std::vector<double>& ks = p.vector("composite.k_slow");
  s.law.k_slow = Eigen::Map<const Eigen::VectorXd>(ks.data(), static_cast<Eigen::Index>(ks.size()));
  s.law.u_max = p.number("composite.u_max");
  s.law.singular_tol = p.number("composite.singular_tol");
  s.law.on_singular = p.text("composite.on_singular") == "saturate"
                          ? CompositeParams::OnSingular::saturate
                          : CompositeParams::OnSingular::stop;
  s.hold = p.number("composite.hold");
  if (p.is_set("composite.targets")) {
    const std::vector<double>& t = p.vector("composite.targets");
    if (t.empty() || t.size() % static_cast<size_t>(n - 1) != 0) {
      throw std::invalid_argument(fmt::format(
          "composite.targets needs q2..q{} of each target: a multiple of {} values, got {}", n,
          n - 1, t.size()));
    }
    for (size_t i = 0; i < t.size(); i += static_cast<size_t>(n - 1))
      s.joint_targets.push_back(Eigen::Map<const Eigen::VectorXd>(t.data() + i, n - 1));
  }
  s.law.validate(n);
  return s;
}

CompositeTarget make_composite_target(CompositeCoordinates& coords, int center,
                                      const Eigen::VectorXd& joint_angles) {
  CompositeTarget t;
  t.q = coords.balanced_posture(joint_angles);
  t.p = coords.p(t.q, center);
  t.sigma_d = coords.evaluate(t.q, Eigen::VectorXd::Zero(coords.n())).sigma_d;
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
  in.q_err = wrapped(q, target.q);
  in.q_err[center] = q[center] - target.q[center];
  const Eigen::VectorXd qw = target.q + in.q_err;  // the copy of q the law works with
  CompositeValues v =
      stages ? coords.evaluate(*stages, qw, center) : coords.evaluate(qw, qd, center);
  in.xi = Eigen::Vector4d(v.p - target.p, v.sigma, v.sigma_d - target.sigma_d, v.sigma_dd);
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
  Eigen::VectorXd x0(2 * n);
  x0 << target.q, Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd J(2 * n, 2 * n);
  for (int j = 0; j < 2 * n; ++j) {
    Eigen::VectorXd a = x0, b = x0;
    a[j] += kJacobianStep;
    b[j] -= kJacobianStep;
    J.col(j) = (field(a) - field(b)) / (2 * kJacobianStep);
  }
  return J;
}

namespace {

class CompositeRuntime final : public Controller {
 public:
  CompositeRuntime(const Scenario& sc, CompositeSettings s)
      : s_(std::move(s)), coords_(sc.model.get()), n_(sc.chain.n), actuator_(sc.chain.actuator) {
    const int c = s_.law.center;
    if (s_.joint_targets.empty()) s_.joint_targets.push_back(Eigen::VectorXd::Zero(n_ - 1));
    for (const Eigen::VectorXd& j : s_.joint_targets) {
      Segment seg;
      seg.target = make_composite_target(coords_, c, j);
      // the linearised closed loop at the target must be stable
      const Eigen::MatrixXd J = composite_closed_loop_jacobian(coords_, s_.law, seg.target);
      seg.linearized = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
      const double d11 = coords_.evaluate(seg.target.q, Eigen::VectorXd::Zero(n_)).M(0, 0);
      seg.predicted = composite_predicted_poles(s_.law, n_, d11);
      const double worst = seg.linearized.real().maxCoeff();
      if (!(worst < 0)) {
        throw std::invalid_argument(fmt::format(
            "composite: the closed loop linearised at the target ({}) is not stable (largest real "
            "part {:.4g}); increase composite.theta or lower K1 (Theorem 1 needs theta^4 K2 (K3 "
            "K4 - K2) > K4^2 K1/d11, d11 = {:.4g})",
            fmt::join(std::vector<double>(seg.target.q.data(), seg.target.q.data() + n_), ", "),
            worst, d11));
      }
      segments_.push_back(std::move(seg));
    }
    u_ = Eigen::VectorXd::Zero(sc.model->nu);
    max_u_joint_ = Eigen::VectorXd::Zero(n_ - 1);
  }

  std::string name() const override { return "composite"; }
  bool samples_every_step() const override { return true; }

  Hold on_section(long, const Crossing&) override {
    Hold h;  // the law acts per step, not at crossings: keep the input of this step
    h.u = u_;
    return h;
  }

  Eigen::VectorXd on_step(const StepState& state) override {
    const double t = state.t;
    const Eigen::VectorXd qpos = state.qpos, qvel = state.qvel;
    last_t_ = t;
    const size_t i = segment_at(t);
    Segment& seg = segments_[i];
    if (!seg.started) {
      seg.started = true;
      seg.from = t;
    }
    const CompositeInputs in =
        composite_inputs(coords_, s_.law.center, seg.target, qpos, qvel, nullptr, &state.stages);
    const CompositeOutput out = composite_step(s_.law, in);
    min_h_ratio_ = std::min(min_h_ratio_, out.h_ratio);
    u_.setZero();
    if (out.singular) {
      ++singular_steps_;
      if (!singular_) {
        singular_ = true;
        singular_time_ = t;
        singular_state_.resize(2 * n_);
        singular_state_ << qpos, qvel;
        singular_ratio_ = out.h_ratio;
      }
      if (s_.law.on_singular == CompositeParams::OnSingular::stop) {
        stop_ = fmt::format(
            "composite: singular point at t = {:.6g} s: |h_c|/h_scale = {:.3g} < "
            "composite.singular_tol = {:.3g} (the centre joint cannot move sigma'''), q = ({})",
            t, out.h_ratio, s_.law.singular_tol,
            fmt::join(std::vector<double>(qpos.data(), qpos.data() + n_), ", "));
        return u_;
      }
    }
    saturated_steps_ += out.saturated ? 1 : 0;
    for (int j = 1; j < n_; ++j) u_[actuator_[j]] = out.tau[j - 1];
    max_u_joint_ = max_u_joint_.cwiseMax(out.tau.cwiseAbs());
    const double umax = out.tau.cwiseAbs().maxCoeff();
    seg.max_u = std::max(seg.max_u, umax);
    const double err = std::max(in.q_err.cwiseAbs().maxCoeff(), qvel.cwiseAbs().maxCoeff());
    seg.coarse.sample(t, err);
    seg.fine.sample(t, err);
    return u_;
  }

  std::string stop_reason() const override { return stop_; }

  std::optional<bool> converged(const Eigen::VectorXd& qpos,
                                const Eigen::VectorXd& qvel) const override {
    if (!stop_.empty()) return false;
    const CompositeTarget& t = segments_[segment_at(last_t_)].target;
    const double err =
        std::max(wrapped(qpos, t.q).cwiseAbs().maxCoeff(), qvel.cwiseAbs().maxCoeff());
    return err < kConvergeTol;
  }

  double converged_since() const override {
    return segments_[segment_at(last_t_)].coarse.since;  // |q - q*|, |qd| < 1e-2 from then on
  }

  nlohmann::json summary() const override {
    nlohmann::json j;
    j["law"] = "composite control, paper 2 eq. (33), Theorem 2";
    j["theta"] = s_.law.theta;
    j["k"] = vec_json(s_.law.k);
    j["center_joint"] = s_.law.center;
    j["k_slow"] = vec_json(s_.law.k_slow);
    j["u_max"] = s_.law.u_max;
    j["singular_tol"] = s_.law.singular_tol;
    j["on_singular"] =
        s_.law.on_singular == CompositeParams::OnSingular::stop ? "stop" : "saturate";
    j["hold"] = s_.hold;
    j["converge_tol"] = kConvergeTol;
    nlohmann::json targets = nlohmann::json::array();
    for (const Segment& seg : segments_) {
      nlohmann::json t;
      t["q"] = vec_json(seg.target.q);
      t["p"] = seg.target.p;
      t["from"] = seg.started ? nlohmann::json(seg.from) : nlohmann::json();
      t["settle_time_1e-2"] = num(seg.coarse.since);
      t["settle_time_1e-6"] = num(seg.fine.since);
      t["max_abs_u"] = seg.max_u;
      t["predicted_poles"] = spectrum_json(seg.predicted);
      t["linearized_poles"] = spectrum_json(seg.linearized);
      targets.push_back(t);
    }
    j["targets"] = targets;
    j["max_abs_u"] = max_u_joint_.size() ? max_u_joint_.maxCoeff() : 0.0;
    j["max_abs_u_joint"] = vec_json(max_u_joint_);
    j["min_h_ratio"] = num(min_h_ratio_);
    j["singular"] = singular_;
    if (singular_) {
      j["singular_time"] = singular_time_;
      j["singular_state"] = vec_json(singular_state_);
      j["singular_h_ratio"] = singular_ratio_;
    }
    j["singular_steps"] = singular_steps_;
    j["saturated_steps"] = saturated_steps_;
    return j;
  }

 private:
  struct Segment {
    CompositeTarget target;
    Eigen::VectorXcd predicted, linearized;
    bool started = false;
    double from = 0, max_u = 0;
    SettleClock coarse{kConvergeTol}, fine{kFineTol};
  };

  size_t segment_at(double t) const {
    if (segments_.size() <= 1 || !(t >= 0)) return 0;
    const double k = std::floor(t / s_.hold + 1e-9);
    return std::min(segments_.size() - 1, static_cast<size_t>(std::max(0.0, k)));
  }

  CompositeSettings s_;
  CompositeCoordinates coords_;
  int n_;
  std::vector<int> actuator_;
  std::vector<Segment> segments_;
  Eigen::VectorXd u_, max_u_joint_;
  double last_t_ = 0;
  double min_h_ratio_ = std::numeric_limits<double>::infinity();
  bool singular_ = false;
  double singular_time_ = 0, singular_ratio_ = 0;
  Eigen::VectorXd singular_state_;
  long singular_steps_ = 0, saturated_steps_ = 0;
  std::string stop_;
};

}  // namespace

std::unique_ptr<Controller> make_composite_controller(const Scenario& scenario) {
  return std::make_unique<CompositeRuntime>(scenario, CompositeSettings::from(scenario));
}

}  // namespace gymsim
