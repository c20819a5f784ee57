#include "plugins/control/ddfc/ddfc_auto_design.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/control/ddfc/ddfc_runtime.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/parallel.h"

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

// How a trial from one start ended.
struct Outcome {
  RunStatus status = RunStatus::ok;
  bool captured = false;
  double time = 0;            // captured: the first crossing of the capture; otherwise the end [s]
  double u_max = 0;           // peak applied input [N m]
  std::vector<double> norms;  // step_norm at every crossing
  double run_epsilon = 0;     // the epsilon of the candidate whose run this is

  std::string text(double horizon, double epsilon) const {
    std::string s = captured ? fmt::format("captured by {:.1f} s", time)
                    : status == RunStatus::ok
                        ? fmt::format("not captured within {:g} s", horizon)
                        : fmt::format("{} at {:.1f} s", to_string(status), time);
    return run_epsilon == epsilon ? s : s + fmt::format(" (the run of eps {})", run_epsilon);
  }
};

// Records the step_norm of every crossing.
class NormLog final : public RunObserver {
 public:
  explicit NormLog(std::vector<double>& norms) : norms_(norms) {}
  void section(const SectionRecord& record) override { norms_.push_back(record.step_norm); }

 private:
  std::vector<double>& norms_;
};

// One trial: the closed loop with its stop conditions set to the rules
Outcome run_trial(const RunSpec& start, const DdfcDesign& d, const DdfcTrial& rules,
                  LawRedesign handover) {
  RunSpec spec = start;
  ClosedLoopSettings& s = spec.settings;
  s.log_dt = 0;
  s.converge_tol = rules.capture_tol;
  s.stop_when_converged = true;
  s.converge_sections = rules.capture_sections;
  if (rules.escape_sections > 0) {
    s.escape_norm = d.settings.epsilon;
    s.escape_sections = rules.escape_sections;
  }
  Outcome o;
  NormLog log(o.norms);
  DdfcSectionLaw law(d, {}, std::move(handover));
  const RunResult r = run_closed_loop(spec, &law, {&log});
  o.status = r.status;
  // stopped on capture, not at the horizon with a shorter run of crossings below the tol
  o.captured = r.status == RunStatus::ok && r.t_converged >= 0 && r.t_end < s.duration;
  o.time = o.captured ? r.t_converged : r.t_end;
  o.u_max = r.max_abs_u;
  o.run_epsilon = d.settings.epsilon;
  return o;
}

// The law with epsilon b acts exactly as with a < b on a trajectory on which no crossing's
// step_norm lies in [a, b): the same pulses, the same trajectory, the same stops (the escape
// bound is epsilon too). Then b's trial is a's, bit for bit, and is not run again.
bool stands_for(const Outcome& a, double b) {
  for (double v : a.norms) {
    if (v >= std::min(a.run_epsilon, b) && v < std::max(a.run_epsilon, b)) return false;
  }
  return true;
}

// A candidate: its design (empty if its gains could not be made) and its trials, from 0.01
// off the orbit and, if captured there, from the scenario's start.
struct Tried {
  Candidate candidate;
  std::optional<DdfcDesign> design;
  std::string failure;  // why there is no design, or why it was not run
  std::vector<Outcome> starts;

  bool captured(size_t start) const { return starts.size() > start && starts[start].captured; }
  // (time, peak input) over the first `count` starts, all captured
  std::tuple<double, double> score(size_t count) const {
    double t = 0, u = 0;
    for (size_t i = 0; i < count; ++i) {
      t = std::max(t, starts[i].time);
      u = std::max(u, starts[i].u_max);
    }
    return {t, u};
  }
  std::string text(double horizon) const {
    const std::string name = candidate.name();
    if (!failure.empty()) return fmt::format("{}: {}", name, failure);
    const double eps = candidate.epsilon;
    std::string s = fmt::format("{}: from 0.01 off {}", name, starts[0].text(horizon, eps));
    if (starts.size() > 1)
      s += fmt::format(", from the scenario's start {}", starts[1].text(horizon, eps));
    double u = 0;
    for (const Outcome& o : starts) u = std::max(u, o.u_max);
    return s + fmt::format(", max |u| {:.0f} N m", u);
  }
};

// every candidate's design, made here one after the other (the gain routines need no threads)
std::vector<Tried> designs(const DdfcDesign& first, const DdfcSettings& base) {
  std::vector<Tried> tried;
  for (const Candidate& c : candidates()) {
    Tried t{c, std::nullopt, "", {}};
    try {
      t.design = with_gains(first, c.choice(base));
      if (!t.design->schur) {
        t.failure =
            fmt::format("not Schur (spectral radius of A_c {:.4f})", t.design->spectral_radius);
      }
    } catch (const std::exception& e) {
      t.failure = fmt::format("design failed ({})", e.what());
    }
    tried.push_back(std::move(t));
  }
  return tried;
}

// the candidates grouped by their gains (members differ in epsilon only), in candidate order
std::vector<std::vector<size_t>> same_gains(const std::vector<Tried>& tried) {
  std::vector<std::vector<size_t>> groups;
  for (size_t i = 0; i < tried.size(); ++i) {
    const Candidate& c = tried[i].candidate;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const std::vector<size_t>& group) {
      const Candidate& o = tried[group.front()].candidate;
      return o.gains == c.gains && o.value == c.value;
    });
    if (g == groups.end()) {
      groups.push_back({i});
    } else {
      g->push_back(i);
    }
  }
  return groups;
}

// The trials of every candidate that has a design: one task per group of equal gains, on
// `threads` threads; within a group a trial is reused where it stands for the next epsilon.
// (`handover`: the law's redesign at a handover of the capture stage, for a candidate's design;
// the starts' interrupt is polled by the calling thread while it waits for the others)
void run_trials(std::vector<Tried>& tried, const std::vector<RunSpec>& starts,
                const DdfcTrial& rules, int threads, double horizon, const Notify& notify,
                const std::function<LawRedesign(const DdfcDesign&)>& handover) {
  const std::vector<std::vector<size_t>> groups = same_gains(tried);
  std::mutex notify_mutex;
  parallel_for(
      static_cast<long>(groups.size()), threads, [] { return 0; },
      [&](long g, int&) {
        // per start, the last candidate of the group tried from it
        std::vector<std::optional<size_t>> last(starts.size());
        for (size_t i : groups[static_cast<size_t>(g)]) {
          Tried& t = tried[i];
          for (size_t s = 0; t.failure.empty() && s < starts.size(); ++s) {
            if (s > 0 && !t.starts[s - 1].captured) break;
            const Outcome* before = last[s] ? &tried[*last[s]].starts[s] : nullptr;
            t.starts.push_back(rules.reuse_runs && before &&
                                       stands_for(*before, t.candidate.epsilon)
                                   ? *before
                                   : run_trial(starts[s], *t.design, rules, handover(*t.design)));
            last[s] = i;
          }
          if (!notify) continue;
          const std::string line = "ddfc auto: " + t.text(horizon);
          std::lock_guard<std::mutex> lock(notify_mutex);
          notify(line);
        }
      },
      starts.front().interrupt);
}

std::string chosen(const DdfcSettings& s, double time, bool from_start, double horizon) {
  const std::string gains = s.gains == DdfcGains::radial
                                ? fmt::format("radial gains, radius {}", s.radius)
                                : fmt::format("LQR gains, R = {} I", s.lqr_r);
  const std::string from =
      from_start ? "from 0.01 off the orbit and from the scenario's initial state"
                 : fmt::format(
                       "from 0.01 off the orbit (no candidate was captured from the scenario's "
                       "initial state within the {:g} s horizon: the run relies on its motion "
                       "coming within epsilon of the orbit)",
                       horizon);
  return fmt::format("auto: chose {} (epsilon {}) as the fastest captured {}, by {:.1f} s", gains,
                     s.epsilon, from, time);
}

// the index of the winner among the candidates captured from the first `count` starts
std::optional<size_t> best_of(const std::vector<Tried>& tried, size_t count) {
  std::optional<size_t> best;
  for (size_t i = 0; i < tried.size(); ++i) {
    if (!tried[i].captured(count - 1) || !tried[i].captured(0)) continue;
    if (!best || tried[i].score(count) < tried[*best].score(count)) best = i;
  }
  return best;
}

}  // namespace

DdfcDesign design_ddfc_auto(const mjModel* m, const ChainInfo& chain, const Section& section,
                            const DdfcSettings& user, const DdfcTrial& trial, const Notify& notify,
                            const Interrupt& interrupt) {
  const auto clock_start = std::chrono::steady_clock::now();
  try {
    check_threads(user.auto_threads);
  } catch (const FieldError& e) {
    throw e.renamed("auto_threads");
  }
  // the orbit and A, B do not depend on the candidate: design once, then swap gains
  DdfcSettings base = user;
  base.design = DdfcDesignKind::projected;
  base.gains = DdfcGains::radial;
  base.fast_radius = 0;  // the candidates are tried as one-stage laws; the schedule comes after
  if (base.capture == DdfcCaptureKind::automatic) base.capture = DdfcCaptureKind::orbit;
  const DdfcDesign first = design_ddfc(m, chain, section, base, interrupt);
  std::vector<Tried> tried = designs(first, base);
  const int n = m->nq;
  Eigen::VectorXd x = first.orbit.x0;
  x.tail(2 * n - 1).array() += 0.01;  // 0.01 off the orbit in every component but q1
  RunSpec off{m, section, x.head(n), x.tail(n), {}, interrupt};
  off.settings.duration = user.auto_horizon;
  RunSpec own = off;
  own.qpos0 = trial.qpos0;
  own.qvel0 = trial.qvel0;
  const auto handover = [&](const DdfcDesign& d) -> LawRedesign {
    if (!d.capture) return {};
    return [m, &chain, &section, &interrupt, d](const Eigen::VectorXd& state) {
      return design_at(d, m, chain, section, state, interrupt);
    };
  };
  run_trials(tried, {off, own}, trial, user.auto_threads, user.auto_horizon, notify, handover);

  std::optional<size_t> best = best_of(tried, 2);
  const bool from_start = best.has_value();
  if (!best) best = best_of(tried, 1);
  std::vector<std::string> lines;
  for (const Tried& t : tried) lines.push_back(t.text(user.auto_horizon));
  if (!best) {
    throw std::runtime_error(
        fmt::format("ddfc auto: no candidate design converges ({})", fmt::join(lines, "; ")));
  }
  const Tried& winner = tried[*best];
  DdfcDesign d = *winner.design;
  d.settings.capture = user.capture;
  d.settings.fast_radius = user.fast_radius;
  add_fast_stage(d);  // on the projected design the candidate is
  d.settings.design = DdfcDesignKind::automatic;
  d.notes.push_back(chosen(d.settings, std::get<0>(winner.score(from_start ? 2 : 1)), from_start,
                           user.auto_horizon));
  for (const std::string& line : lines) d.notes.push_back("auto tried: " + line);
  d.design_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return d;
}

}  // namespace gymsim
