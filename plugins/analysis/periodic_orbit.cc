#include "plugins/analysis/periodic_orbit.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/base/json_output.h"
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
  HalfRevolution(const mjModel* m, const ChainInfo& chain, double qd1, double max_time)
      : n_(chain.n),
        qd1_(qd1),
        top_(chain.top_angle),
        max_time_(max_time),
        sim_(m, Section{0, chain.top_angle + M_PI, qd1 > 0 ? 1 : -1}) {}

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

// Newton's start points: the guess, or the grid points ordered by |F|, the best max_seeds
std::vector<Eigen::VectorXd> seeds(HalfRevolution& F, int dim, const ShootOptions& opt) {
  if (opt.guess) return {*opt.guess};
  std::vector<std::pair<double, Eigen::VectorXd>> grid;
  const int per_axis = std::max(3, static_cast<int>(std::floor(std::pow(441.0, 1.0 / dim))));
  long total = 1;
  for (int i = 0; i < dim; ++i) total *= per_axis;
  for (long idx = 0; idx < total; ++idx) {
    Eigen::VectorXd z(dim);
    long r = idx;
    for (int i = 0; i < dim; ++i, r /= per_axis) {
      z[i] = -opt.search_range +
             2 * opt.search_range * static_cast<double>(r % per_axis) / (per_axis - 1);
    }
    const double f = size_of(F(z));
    if (std::isfinite(f)) grid.emplace_back(f, z);
  }
  std::sort(grid.begin(), grid.end(),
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

// The symmetric half revolution was found but the full one does not close: say why.
[[noreturn]] void not_periodic(const mjModel* m, Simulator& sim, const PeriodicOrbit& orbit,
                               const Eigen::VectorXd& x1, double tol) {
  const int n = m->nq;
  sim.set_state(0, orbit.x0.head(n), orbit.x0.tail(n));
  const double e0 = sim.energy();
  sim.set_state(0, x1.head(n), x1.tail(n));
  const double change = sim.energy() - e0;
  bool damped = false;
  for (int i = 0; i < m->nv && !(m->opt.disableflags & mjDSBL_PASSIVE); ++i)
    damped = damped || m->dof_damping[i] > 0;
  std::string why;
  if (damped) {
    why = fmt::format(
        "; the joint damping changes the energy by {:.3g} J per revolution, so the free motion "
        "has no periodic orbit",
        change);
  } else if (m->opt.integrator == mjINT_EULER) {
    why = fmt::format(
        "; Euler's integration changes the energy by {:.3g} J per revolution, so the simulated "
        "free motion has no periodic orbit (RK4 keeps it)",
        change);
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
      "a revolution (|P(x0) - x0| = {:.3g} > `return_tol` = {:.3g}){}",
      fmt::join(orbit.x0, ", "), orbit.residual, tol, why));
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
  HalfRevolution F(m, chain, qd1, opt.max_time);
  double best = INFINITY;
  for (const Eigen::VectorXd& seed : seeds(F, dim, opt)) {
    const NewtonResult solved = newton(F, seed, opt);
    best = std::min(best, solved.size);
    if (solved.size > opt.tolerance) continue;
    PeriodicOrbit orbit;
    orbit.x0 = F.start(solved.z);
    orbit.boundary = solved.size;
    orbit.iterations = solved.iterations;
    // one full revolution, handstand to handstand
    Simulator full(m, Section{0, chain.top_angle, qd1 > 0 ? 1 : -1});
    auto image =
        poincare_map(full, orbit.x0.head(n), orbit.x0.tail(n), {}, 0, within(2 * opt.max_time));
    if (!image) continue;
    Eigen::VectorXd x1(2 * n);
    x1 << image->x.qpos, image->x.qvel;
    orbit.period = image->time;
    orbit.residual = (x1 - orbit.x0).norm();
    if (orbit.residual > opt.return_tol) not_periodic(m, full, orbit, x1, opt.return_tol);
    return orbit;
  }
  if (opt.guess) {
    throw std::runtime_error(fmt::format(
        "no symmetric periodic orbit for qd1 = {} near `guess` = ({}) (best |q2..qn| at the "
        "bottom: {:.3g})",
        qd1, fmt::join(*opt.guess, ", "), best));
  }
  throw std::runtime_error(fmt::format(
      "no symmetric periodic orbit for qd1 = {} from a grid of qd2..qd{} in [-{}, {}] (best "
      "|q2..qn| at the bottom: {:.3g}); try `guess`",
      qd1, n, opt.search_range, opt.search_range, best));
}

nlohmann::json PeriodicOrbit::to_json() const {
  return {{"x0", vector_json(x0)},
          {"period", period},
          {"residual", residual},
          {"boundary_residual", boundary},
          {"iterations", iterations}};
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
