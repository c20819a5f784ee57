#include "plugins/control/ddfc_auto_design.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/control/ddfc_runtime.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim {
namespace {

struct Candidate {
  DdfcGains gains;
  double value;  // radius or R
  double epsilon;

  // the user's weights and radius, this candidate's gains, value and epsilon
  DdfcGainChoice choice(const DdfcSettings& user) const {
    DdfcGainChoice c{gains, user.radius, user.lqr_q, user.lqr_r, user.poles, epsilon};
    (gains == DdfcGains::radial ? c.radius : c.lqr_r) = value;
    return c;
  }
  std::string name() const { return fmt::format("{} {} eps {}", to_string(gains), value, epsilon); }
};

std::vector<Candidate> candidates() {
  std::vector<Candidate> c;
  for (double eps : {0.5, 1.0, 2.0}) {
    for (double r : {0.8, 0.9}) c.push_back({DdfcGains::radial, r, eps});
    for (double R : {1e-4, 1e-6}) c.push_back({DdfcGains::lqr, R, eps});
  }
  return c;
}

// the worst time to converge and the peak input over the two starts; nullopt if either fails
struct Trial {
  double time = 0, u_max = 0;
};

std::optional<Trial> try_design(const mjModel* m, const Section& section, const DdfcDesign& d,
                                const DdfcTrial& trial) {
  if (!d.schur) return std::nullopt;
  const int n = m->nq;
  // 0.01 off the orbit in every component but q1, and the scenario's own start
  Eigen::VectorXd off = d.orbit.x0;
  off.tail(2 * n - 1).array() += 0.01;
  RunSpec spec{m, section, off.head(n), off.tail(n), {}};
  spec.settings.duration = trial.duration;
  spec.settings.log_dt = 0;
  spec.settings.converge_tol = 1e-8;
  spec.settings.stop_when_converged = true;
  Trial t;
  for (int start = 0; start < 2; ++start) {
    if (start == 1) {
      spec.qpos0 = trial.qpos0;
      spec.qvel0 = trial.qvel0;
    }
    Controller controller = make_ddfc_controller(d);
    const RunResult r = run_controller(spec, controller);
    if (r.status != RunStatus::ok || !(r.t_converged >= 0)) return std::nullopt;
    t.time = std::max(t.time, r.t_converged);
    t.u_max = std::max(t.u_max, r.max_abs_u);
  }
  return t;
}

std::string chosen(const DdfcSettings& s) {
  const std::string gains = s.gains == DdfcGains::radial
                                ? fmt::format("radial gains, radius {}", s.radius)
                                : fmt::format("LQR gains, R = {} I", s.lqr_r);
  return fmt::format(
      "auto: chose {} (epsilon {}) as the fastest of the candidates that converge both from 0.01 "
      "off the orbit and from the scenario's initial state",
      gains, s.epsilon);
}

}  // namespace

DdfcDesign design_ddfc_auto(const mjModel* m, const ChainInfo& chain, const Section& section,
                            const DdfcSettings& user, const DdfcTrial& trial,
                            const Notify& notify) {
  // the orbit and A, B do not depend on the candidate: design once, then swap gains
  DdfcSettings base = user;
  base.design = DdfcDesignKind::projected;
  base.gains = DdfcGains::radial;
  const DdfcDesign first = design_ddfc(m, chain, section, base);
  std::optional<DdfcDesign> best;
  Trial best_trial{INFINITY, INFINITY};
  std::vector<std::string> tried;
  for (const Candidate& c : candidates()) {
    std::optional<DdfcDesign> d;
    try {
      d = with_gains(first, c.choice(base));
    } catch (const std::exception& e) {
      tried.push_back(fmt::format("{}: design failed ({})", c.name(), e.what()));
      continue;
    }
    const std::optional<Trial> t = try_design(m, section, *d, trial);
    tried.push_back(t ? fmt::format("{}: converges by {:.1f} s, max |u| {:.0f} N m", c.name(),
                                    t->time, t->u_max)
                      : fmt::format("{}: does not converge", c.name()));
    if (notify) notify("ddfc auto: " + tried.back());
    if (t && (t->time < best_trial.time - 1e-9 ||
              (t->time < best_trial.time + 1e-9 && t->u_max < best_trial.u_max))) {
      best = std::move(d);
      best_trial = *t;
    }
  }
  if (!best) {
    throw std::runtime_error(
        fmt::format("ddfc auto: no candidate design converges ({})", fmt::join(tried, "; ")));
  }
  best->settings.design = DdfcDesignKind::automatic;
  best->notes.push_back(chosen(best->settings));
  for (const std::string& t : tried) best->notes.push_back("auto tried: " + t);
  return *best;
}

}  // namespace gymsim
