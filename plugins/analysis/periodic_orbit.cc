#include "plugins/analysis/periodic_orbit.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugins/analysis/linearize.h"
#include "plugins/base/field_error.h"
#include "plugins/base/json_output.h"
#include "plugins/sim/parallel.h"
#include "plugins/sim/poincare_map.h"

namespace gymsim {
namespace {

PoincareMapOptions within(double max_time) {
  PoincareMapOptions o;
  o.max_time = max_time;
  return o;
}

class HalfRevolution {
 public:
  HalfRevolution(const mjModel* m, const ChainInfo& chain, double qd1, double max_time,
                 const Interrupt& interrupt)
      : n_(chain.n),
        qd1_(qd1),
        top_(chain.top_angle),
        max_time_(max_time),
        sim_(m, Section{0, chain.top_angle + M_PI, qd1 > 0 ? 1 : -1}) {
    sim_.set_interrupt(interrupt);
  }

  Eigen::VectorXd start(const Eigen::VectorXd& z) const {
    Eigen::VectorXd x(2 * n_);
    x.setZero();
    x[0] = top_;
    x[n_] = qd1_;
    x.tail(n_ - 1) = z;
    return x;
  }

  // F(z) = (q2..qn) at the bottom; NaN when the bottom is not reached
  Eigen::VectorXd operator()(const Eigen::VectorXd& z) {
    const Eigen::VectorXd x = start(z);
    auto image = poincare_map(sim_, x.head(n_), x.tail(n_), {}, 0, within(max_time_));
    if (!image) return Eigen::VectorXd::Constant(n_ - 1, std::numeric_limits<double>::quiet_NaN());
    return image->x.qpos.tail(n_ - 1);
  }

 private:
  int n_;
  double qd1_, top_, max_time_;
  Simulator sim_;
};

double size_of(const Eigen::VectorXd& f) {
  return f.allFinite() ? f.cwiseAbs().maxCoeff() : INFINITY;
}

// The half revolution of each worker thread (one Simulator, so one mjData, each).
struct Shooter {
  const mjModel* m;
  const ChainInfo& chain;
  double qd1, max_time;
  Interrupt interrupt;
  std::unique_ptr<HalfRevolution> operator()() const {
    return std::make_unique<HalfRevolution>(m, chain, qd1, max_time, interrupt);
  }
};

// Newton's start points: the guess, or the grid points ordered by |F|, the best max_seeds (the
// grid evaluated on opt.threads threads; the order is the same on any number)
std::vector<Eigen::VectorXd> seeds(const Shooter& shooter, int dim, const ShootOptions& opt) {
  if (opt.guess) return {*opt.guess};
  const int per_axis = std::max(
      3, static_cast<int>(std::floor(std::pow(static_cast<double>(opt.grid_points), 1.0 / dim))));
  long total = 1;
  for (int i = 0; i < dim; ++i) total *= per_axis;
  std::vector<std::pair<double, Eigen::VectorXd>> all(static_cast<size_t>(total));
  std::vector<std::pair<double, Eigen::VectorXd>> grid;
  // the grid's half revolutions within grid_max_time, or, where none reaches the bottom that
  // soon (a slow swing), within max_time
  for (const double limit : {std::min(shooter.max_time, opt.grid_max_time), shooter.max_time}) {
    Shooter quick = shooter;
    quick.max_time = limit;
    parallel_for(
        total, opt.threads, quick,
        [&](long idx, std::unique_ptr<HalfRevolution>& F) {
          Eigen::VectorXd z(dim);
          long r = idx;
          for (int i = 0; i < dim; ++i, r /= per_axis) {
            z[i] = -opt.search_range +
                   2 * opt.search_range * static_cast<double>(r % per_axis) / (per_axis - 1);
          }
          all[static_cast<size_t>(idx)] = {size_of((*F)(z)), z};
        },
        opt.interrupt);
    for (auto& g : all) {
      if (std::isfinite(g.first)) grid.push_back(std::move(g));
    }
    if (!grid.empty() || limit >= shooter.max_time) break;
  }
  std::stable_sort(grid.begin(), grid.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  if (static_cast<int>(grid.size()) > opt.max_seeds) grid.resize(opt.max_seeds);
  std::vector<Eigen::VectorXd> out;
  for (auto& g : grid) out.push_back(std::move(g.second));
  return out;
}

struct NewtonResult {
  Eigen::VectorXd z;
  double size = INFINITY;  // max |F(z)|
  int iterations = 0;
};

// Newton's method on F from z, with a central-difference Jacobian (step ~ 1e-6 relative) and a
// backtracking line search that accepts the first fraction of the step that reduces |F|
NewtonResult newton(HalfRevolution& F, Eigen::VectorXd z, const ShootOptions& opt) {
  const Eigen::Index dim = z.size();
  Eigen::VectorXd f = F(z);
  double fz = size_of(f);
  int it = 0;
  for (; it < opt.max_iterations && std::isfinite(fz) && fz > opt.tolerance; ++it) {
    // Newton converges quadratically near a root: a seed still far after a dozen steps leads
    // nowhere (measured: every orbit of the shipped robots and 12 random ones converges within
    // 8 from its seed)
    if (it >= 12 && fz > 1e-3) break;
    Eigen::MatrixXd J(dim, dim);
    for (Eigen::Index i = 0; i < dim; ++i) {
      const double h = 1e-6 * std::max(1.0, std::abs(z[i]));
      Eigen::VectorXd zp = z, zm = z;
      zp[i] += h;
      zm[i] -= h;
      J.col(i) = (F(zp) - F(zm)) / (2 * h);
    }
    if (!J.allFinite()) break;
    const Eigen::VectorXd step = J.colPivHouseholderQr().solve(-f);
    double lambda = 1;
    bool improved = false;
    for (int b = 0; b < 12; ++b, lambda /= 2) {
      const Eigen::VectorXd zt = z + lambda * step;
      const Eigen::VectorXd ft = F(zt);
      if (size_of(ft) < fz) {
        z = zt;
        f = ft;
        fz = size_of(ft);
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  return {z, fz, it};
}

// Newton from each seed, the seeds shared out over opt.threads threads, in seed order
std::vector<NewtonResult> solve(const Shooter& shooter, const std::vector<Eigen::VectorXd>& seeds,
                                const ShootOptions& opt) {
  std::vector<NewtonResult> out(seeds.size());
  parallel_for(
      static_cast<long>(seeds.size()), opt.threads, shooter,
      [&](long i, std::unique_ptr<HalfRevolution>& F) {
        out[static_cast<size_t>(i)] = newton(*F, seeds[static_cast<size_t>(i)], opt);
      },
      opt.interrupt);
  return out;
}

bool has_damping(const mjModel* m) {
  bool damped = false;
  for (int i = 0; i < m->nv && !(m->opt.disableflags & mjDSBL_PASSIVE); ++i)
    damped = damped || m->dof_damping[i] > 0;
  return damped;
}

// The symmetric half revolution was found but the full one does not close: say why.
[[noreturn]] void not_periodic(const mjModel* m, Simulator& sim, const PeriodicOrbit& orbit,
                               const Eigen::VectorXd& x1, double tol, const std::string& nearest) {
  const int n = m->nq;
  sim.set_state(0, orbit.x0.head(n), orbit.x0.tail(n));
  const double e0 = sim.energy();
  sim.set_state(0, x1.head(n), x1.tail(n));
  const double change = sim.energy() - e0;
  const bool damped = has_damping(m);
  std::string why;
  if (damped) {
    why = fmt::format(
        "; the joint damping changes the energy by {:.3g} J per revolution, so the free motion "
        "has no periodic orbit",
        change);
  } else if (m->opt.integrator == mjINT_EULER || m->opt.integrator == mjINT_IMPLICIT) {
    why = fmt::format(
        "; {} integration changes the energy by {:.3g} J per revolution, so the simulated "
        "free motion has no periodic orbit (RK4 keeps it)",
        m->opt.integrator == mjINT_EULER ? "Euler's" : "the implicit", change);
  } else {
    // a conservative chain: the symmetric half revolution closes only as far as the integrator
    // keeps the time symmetry (q, qd, t) -> (-q, qd, -t)
    why = fmt::format(
        "; the energy changes by {:.3g} J per revolution: the {} s step keeps the time symmetry "
        "the shooting relies on only to this residual, so shorten the step or raise `return_tol`",
        change, m->opt.timestep);
  }
  throw std::runtime_error(fmt::format(
      "no periodic orbit: the symmetric swing from x0 = ({}) does not return to itself after "
      "a revolution (|P(x0) - x0| = {:.3g} > `return_tol` = {:.3g}){}{}",
      fmt::join(orbit.x0, ", "), orbit.residual, tol, why, nearest));
}

// One full revolution from x0 on the handstand section of `full`: the orbit's period, residual
// and joint motion, and the state it comes back to in x1; nothing when it does not come back.
std::optional<PeriodicOrbit> revolution(Simulator& full, int n, const Eigen::VectorXd& x0,
                                        double max_time, Eigen::VectorXd& x1) {
  PeriodicOrbit orbit;
  orbit.x0 = x0;
  PoincareMapOptions o = within(max_time);
  double travel = 0;  // the joints' total travel [rad]: sum over j >= 2 of the integral of |qd_j|
  double t_prev = 0;
  o.after_step = [&](const Simulator& sim) {
    travel += sim.qvel().tail(n - 1).cwiseAbs().sum() * (sim.time() - t_prev);
    t_prev = sim.time();
  };
  auto image = poincare_map(full, x0.head(n), x0.tail(n), {}, 0, o);
  if (!image) return std::nullopt;
  orbit.joint_motion = travel / (2 * M_PI);
  x1.resize(2 * n);
  x1 << image->x.qpos, image->x.qvel;
  orbit.period = image->time;
  orbit.residual = (x1 - orbit.x0).norm();
  return orbit;
}

// the orbit of `found` with the least joint motion, the others listed with it
PeriodicOrbit least_joint_motion(std::vector<PeriodicOrbit> found) {
  std::stable_sort(found.begin(), found.end(), [](const PeriodicOrbit& a, const PeriodicOrbit& b) {
    return a.joint_motion < b.joint_motion;
  });
  PeriodicOrbit best = found.front();
  for (size_t i = 1; i < found.size(); ++i) {
    best.others.push_back(
        {found[i].x0, found[i].period, found[i].residual, found[i].joint_motion, {}});
  }
  return best;
}

// "; the nearest qd1 with one is Q rad/s" for the nearest qd1 of the same sign, within 4 rad/s
// in steps of 0.25, where a coarse grid (81 points, 3 seeds) finds an orbit that closes
std::string nearest_with_orbit(const mjModel* m, const ChainInfo& chain, double qd1,
                               const ShootOptions& opt) {
  ShootOptions coarse = opt;
  coarse.max_seeds = 3;
  coarse.grid_points = 81;
  coarse.name_nearest = false;
  for (double d = 0.25; d <= 4 + 1e-9; d += 0.25) {
    for (const double q : {qd1 + d, qd1 - d}) {
      if (q * qd1 <= 0) continue;
      try {
        find_symmetric_orbit(m, chain, q, coarse);
        return fmt::format("; the nearest qd1 with one is {:g} rad/s", q);
      } catch (const std::runtime_error&) {
        // none there either
      }
    }
  }
  return "; none within 4 rad/s of it either";
}

}  // namespace

PeriodicOrbit find_symmetric_orbit(const mjModel* m, const ChainInfo& chain, double qd1,
                                   const ShootOptions& opt) {
  if (!std::isfinite(qd1) || qd1 == 0) throw FieldError("qd1", "must be a finite, non-zero rate");
  const int n = chain.n;
  const int dim = n - 1;
  if (opt.guess && opt.guess->size() != dim) {
    throw FieldError("guess",
                     fmt::format("needs {} values (qd2..qd{}), got {}", dim, n, opt.guess->size()));
  }
  if (!(opt.return_tol > 0)) throw FieldError("return_tol", "must be > 0");
  require_smooth(m, "shooting");
  const Shooter shooter{m, chain, qd1, opt.max_time, opt.interrupt};
  const std::unique_ptr<HalfRevolution> F = shooter();
  Simulator full(m, Section{0, chain.top_angle, qd1 > 0 ? 1 : -1});
  full.set_interrupt(opt.interrupt);
  double best = INFINITY;
  std::vector<PeriodicOrbit> found;
  std::optional<std::pair<PeriodicOrbit, Eigen::VectorXd>> open;  // the first that did not close
  for (const NewtonResult& solved : solve(shooter, seeds(shooter, dim, opt), opt)) {
    best = std::min(best, solved.size);
    if (solved.size > opt.tolerance) continue;
    const Eigen::VectorXd x0 = F->start(solved.z);
    const auto same = [&](const PeriodicOrbit& o) {
      return (o.x0 - x0).norm() <= 1e-6 * std::max(1.0, x0.norm());
    };
    if (std::any_of(found.begin(), found.end(), same)) continue;
    Eigen::VectorXd x1;
    std::optional<PeriodicOrbit> orbit = revolution(full, n, x0, 2 * opt.max_time, x1);
    if (!orbit) continue;
    orbit->boundary = solved.size;
    orbit->iterations = solved.iterations;
    if (orbit->residual > opt.return_tol) {
      if (!open) open.emplace(*orbit, x1);
      continue;
    }
    found.push_back(*orbit);
  }
  if (!found.empty()) return least_joint_motion(std::move(found));
  // without a guess, where the grid found nothing that closes: the nearest qd1 that has an orbit
  // (a damped chain, or one integrated by Euler or implicitly, has no orbit at any qd1)
  const auto nearest = [&] {
    const bool conservative = !has_damping(m) && m->opt.integrator == mjINT_RK4;
    return opt.guess || !opt.name_nearest || !conservative ? std::string()
                                                           : nearest_with_orbit(m, chain, qd1, opt);
  };
  if (open) not_periodic(m, full, open->first, open->second, opt.return_tol, nearest());
  if (opt.guess) {
    throw std::runtime_error(fmt::format(
        "no symmetric periodic orbit for qd1 = {} near `guess` = ({}) (best |q2..qn| at the "
        "bottom: {:.3g})",
        qd1, fmt::join(*opt.guess, ", "), best));
  }
  throw std::runtime_error(fmt::format(
      "no symmetric periodic orbit for qd1 = {} from a grid of qd2..qd{} in [-{}, {}] (best "
      "|q2..qn| at the bottom: {:.3g}){}",
      qd1, n, opt.search_range, opt.search_range, best, nearest()));
}

void add_multipliers(const mjModel* m, const ChainInfo& chain, PeriodicOrbit& orbit,
                     const Interrupt& interrupt) {
  const Section section{0, chain.top_angle, orbit.x0[chain.n] > 0 ? 1 : -1};
  const auto of = [&](const Eigen::VectorXd& x0) {
    LinearizeOptions o;  // A does not depend on the pulse
    o.interrupt = interrupt;
    const Eigen::MatrixXd A = linearize_poincare_map(m, section, x0, o).A;
    Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
    std::sort(e.data(), e.data() + e.size(),
              [](const std::complex<double>& a, const std::complex<double>& b) {
                return std::abs(a) > std::abs(b);
              });
    return e;
  };
  orbit.multipliers = of(orbit.x0);
  for (PeriodicOrbit::Other& o : orbit.others) o.multipliers = of(o.x0);
}

nlohmann::json PeriodicOrbit::to_json() const {
  nlohmann::json j = {{"x0", vector_json(x0)},    {"period", period},
                      {"residual", residual},     {"boundary_residual", boundary},
                      {"iterations", iterations}, {"joint_motion", joint_motion}};
  if (multipliers.size()) j["multipliers"] = spectrum_json(multipliers);
  nlohmann::json list = nlohmann::json::array();
  for (const Other& o : others) {
    nlohmann::json e = {{"x0", vector_json(o.x0)},
                        {"period", o.period},
                        {"residual", o.residual},
                        {"joint_motion", o.joint_motion}};
    if (o.multipliers.size()) e["multipliers"] = spectrum_json(o.multipliers);
    list.push_back(e);
  }
  j["others"] = list;
  return j;
}

nlohmann::json shoot_json(const mjModel* m, const ChainInfo& chain, double qd1,
                          const ShootOptions& options) {
  PeriodicOrbit orbit = find_symmetric_orbit(m, chain, qd1, options);
  add_multipliers(m, chain, orbit, options.interrupt);
  return orbit.to_json();
}

const CommandDoc& shoot_doc() {
  static const CommandDoc doc{
      "shoot",
      "find the symmetric periodic giant swing through the handstand",
      {{"model", "the robot (or scenario) MJCF file"},
       {"qd1", "qd1 at the handstand [rad/s]"},
       {"guess", "Newton's start for qd2..qdn [rad/s] (default: a grid search)"},
       {"tol", "the largest |P(x0) - x0| after one revolution of an orbit"}}};
  return doc;
}

}  // namespace gymsim
