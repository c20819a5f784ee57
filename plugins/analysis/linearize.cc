#include "plugins/analysis/linearize.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/base/json_output.h"
#include "plugins/mujoco/chain.h"
#include "plugins/sim/parallel.h"
#include "plugins/sim/poincare_map.h"

namespace gymsim {

Eigen::VectorXd SectionCoordinates::to_z(const Eigen::VectorXd& x) const {
  if (full) return x;
  Eigen::VectorXd z(size());
  for (int i = 0, k = 0; i < 2 * n; ++i) {
    if (i != section.joint) z[k++] = x[i];
  }
  return z;
}

Eigen::VectorXd SectionCoordinates::to_x(const Eigen::VectorXd& z) const {
  if (full) return z;
  Eigen::VectorXd x(2 * n);
  for (int i = 0, k = 0; i < 2 * n; ++i) x[i] = i == section.joint ? section.level : z[k++];
  return x;
}

std::vector<std::string> SectionCoordinates::names() const {
  std::vector<std::string> out;
  for (int i = 0; i < 2 * n; ++i) {
    if (!full && i == section.joint) continue;
    out.push_back(i < n ? fmt::format("q{}", i + 1) : fmt::format("qd{}", i - n + 1));
  }
  return out;
}

void check_pulse_length(double tau, double timestep) {
  if (!(tau >= timestep && tau <= kMaxPulse)) {
    throw FieldError("tau", fmt::format("= {} s must be from one model timestep ({} s) to {} s",
                                        tau, timestep, kMaxPulse));
  }
}

namespace {

void check_on_section(const Section& section, const Eigen::VectorXd& x, int n) {
  if (x.size() != 2 * n) {
    throw FieldError("state", fmt::format("needs {} values (q, qd), got {}", 2 * n, x.size()));
  }
  if (!x.allFinite()) throw FieldError("state", "has a non-finite entry");
  const double off = std::remainder(x[section.joint] - section.level, 2 * M_PI);
  if (std::abs(off) > 1e-9) {
    throw FieldError("state", fmt::format("is not on the section (q{} = {}, level {} mod 2 pi)",
                                          section.joint + 1, x[section.joint], section.level));
  }
}

void check_options(const LinearizeOptions& opt, double timestep) {
  check_pulse_length(pulse_length(opt, timestep), timestep);
  // Central differences of a map computed to ~1e-12 (the located crossings): below these steps
  // the difference is rounding (1e-300 N m gives B = 0 exactly), above them the map is not
  // linear over the step (the rollouts leave the section's neighbourhood)
  if (!(opt.state_step >= 1e-10 && opt.state_step <= 0.1))
    throw FieldError("state_step", fmt::format("= {:g} is outside [1e-10, 0.1]", opt.state_step));
  if (!(opt.input_step >= 1e-8 && opt.input_step <= 100))
    throw FieldError("input_step",
                     fmt::format("= {:g} is outside [1e-08, 100] [N m]", opt.input_step));
  check_threads(opt.threads);
}

// the input difference stays inside the actuator's range: u = +-step must not saturate
Eigen::VectorXd input_steps(const Actuation& actuation, double input_step) {
  Eigen::VectorXd steps(actuation.size());
  for (int j = 0; j < actuation.size(); ++j) {
    const double room = std::min(actuation.upper()[j], -actuation.lower()[j]);
    if (!(room > 0)) {
      throw std::invalid_argument(fmt::format(
          "linearize: the torque range of joint {} is [{}, {}], so a pulse of either sign "
          "would saturate",
          actuation.joints()[j] + 1, actuation.lower()[j], actuation.upper()[j]));
    }
    steps[j] = std::min(input_step, 0.5 * room);
  }
  return steps;
}

// a rollout thread's simulator, polling `interrupt` before every step
std::unique_ptr<Simulator> interruptible(const mjModel* m, const Section& section,
                                         const Interrupt& interrupt) {
  auto sim = std::make_unique<Simulator>(m, section);
  sim->set_interrupt(interrupt);
  return sim;
}

// why rollout r found no image: the state does not swing through the section that way
std::string no_return(const Section& section, long r, double max_time) {
  return fmt::format(
      "linearize: the state{} did not cross the section q{} = {:g} {} again within {:g} s: it "
      "does not swing through the section that way (section.direction, the sign of qd{} in the "
      "state or ddfc.orbit_qd1, or a step too large)",
      r == 0 ? "" : fmt::format(" of rollout {} (a step from it)", r), section.joint + 1,
      section.level, section.direction > 0 ? "with q increasing" : "with q decreasing", max_time,
      section.joint + 1);
}

}  // namespace

Eigen::MatrixXd step_transition_jacobian(mjModel* m, mjData* d, const Eigen::VectorXd& qpos,
                                         const Eigen::VectorXd& qvel, double h, double eps) {
  const int n = m->nq;
  const double dt = m->opt.timestep;
  m->opt.timestep = h;
  Eigen::MatrixXd J(2 * n, 2 * n);
  Eigen::VectorXd plus(2 * n), minus(2 * n);
  for (int c = 0; c < 2 * n; ++c) {
    for (int sign : {1, -1}) {
      Eigen::Map<Eigen::VectorXd>(d->qpos, n) = qpos;
      Eigen::Map<Eigen::VectorXd>(d->qvel, n) = qvel;
      Eigen::Map<Eigen::VectorXd>(d->ctrl, m->nu).setZero();
      (c < n ? d->qpos[c] : d->qvel[c - n]) += sign * eps;
      mj_step(m, d);
      Eigen::VectorXd& out = sign > 0 ? plus : minus;
      out << Eigen::Map<const Eigen::VectorXd>(d->qpos, n),
          Eigen::Map<const Eigen::VectorXd>(d->qvel, n);
    }
    J.col(c) = (plus - minus) / (2 * eps);
  }
  m->opt.timestep = dt;
  return J;
}

PoincareLinearization linearize_poincare_map(const mjModel* m, const Section& section,
                                             const Eigen::VectorXd& x,
                                             const LinearizeOptions& options) {
  LinearizeOptions opt = options;
  opt.tau = pulse_length(options, m->opt.timestep);
  const int n = m->nq;
  check_on_section(section, x, n);
  require_smooth(m, "linearize");
  const Actuation actuation(m);
  const int nu = actuation.size();
  check_options(opt, m->opt.timestep);
  PoincareLinearization lin;
  lin.coords = SectionCoordinates{n, section, opt.full};
  lin.x = x;
  lin.tau = *opt.tau;
  const int nz = lin.coords.size();
  const Eigen::VectorXd z0 = lin.coords.to_z(x);

  // rollouts: 0 the nominal image, then +/- for each state and each input column
  const long count = 1 + 2 * (nz + nu);
  std::vector<Eigen::VectorXd> images(count);
  std::vector<double> times(count);
  std::vector<double> steps(nz + nu);
  for (int i = 0; i < nz; ++i) steps[i] = opt.state_step * std::max(1.0, std::abs(z0[i]));
  lin.input_steps = input_steps(actuation, opt.input_step);
  for (int j = 0; j < nu; ++j) steps[nz + j] = lin.input_steps[j];
  // a start perturbed off the section (full coordinates) must not count the
  // crossing it makes right away
  PoincareMapOptions map_options;
  map_options.max_time = opt.max_time;

  parallel_for(
      count, opt.threads, [&] { return interruptible(m, section, opt.interrupt); },
      [&](long r, std::unique_ptr<Simulator>& sim) {
        Eigen::VectorXd z = z0;
        Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
        if (r > 0) {
          const long c = (r - 1) / 2;
          const double sign = (r - 1) % 2 == 0 ? 1.0 : -1.0;
          if (c < nz) {
            z[c] += sign * steps[c];
          } else {
            u[c - nz] += sign * steps[c];
          }
        }
        Eigen::VectorXd start = opt.full ? z : lin.coords.to_x(z);
        PoincareMapOptions o = map_options;
        o.min_time = 0.01;  // the first crossing is at least this far away for any real swing
        auto image = poincare_map(*sim, start.head(n), start.tail(n), u, *opt.tau, o);
        if (!image) throw std::runtime_error(no_return(section, r, opt.max_time));
        Eigen::VectorXd xi(2 * n);
        xi << image->x.qpos, image->x.qvel;
        images[r] = xi;
        times[r] = image->time;
      },
      opt.interrupt);

  lin.image = images[0];
  lin.return_time = times[0];
  if (*opt.tau >= lin.return_time) {
    throw FieldError("tau", fmt::format("= {} s must be shorter than the return time to the "
                                        "section, T = {:.6f} s",
                                        *opt.tau, lin.return_time));
  }
  lin.A.resize(nz, nz);
  lin.B.resize(nz, nu);
  for (int c = 0; c < nz + nu; ++c) {
    const Eigen::VectorXd d =
        (lin.coords.to_z(images[1 + 2 * c]) - lin.coords.to_z(images[2 + 2 * c])) / (2 * steps[c]);
    if (c < nz) {
      lin.A.col(c) = d;
    } else {
      lin.B.col(c - nz) = d;
    }
  }
  return lin;
}

Eigen::MatrixXd variational_poincare_jacobian(const mjModel* m, const Section& section,
                                              const Eigen::VectorXd& x,
                                              const LinearizeOptions& options) {
  LinearizeOptions opt = options;
  opt.tau = pulse_length(options, m->opt.timestep);
  const int n = m->nq;
  check_on_section(section, x, n);
  // the per-step Jacobians need a model whose timestep can be set to each step's length
  ModelPtr fd_model = copy_model(m);
  DataPtr fd_data = make_data(fd_model.get());
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(2 * n, 2 * n);

  Simulator sim(m, section);
  sim.set_interrupt(opt.interrupt);
  PoincareMapOptions o;
  o.max_time = opt.max_time;
  o.min_time = 0.01;
  o.after_step = [&](const Simulator& s) {
    const Simulator::StepRecord step = s.last_step();
    phi = step_transition_jacobian(fd_model.get(), fd_data.get(), step.qpos0, step.qvel0, step.h) *
          phi;
  };
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(sim.actuation().size());
  auto image = poincare_map(sim, x.head(n), x.tail(n), u0, *opt.tau, o);
  if (!image)
    throw std::runtime_error("variational Jacobian: the orbit did not return to the section");

  // f = xdot at the image; correct for the return time (the image stays on g = q_j - level = 0)
  fd_model->opt.timestep = m->opt.timestep;
  Eigen::Map<Eigen::VectorXd>(fd_data->qpos, n) = image->x.qpos;
  Eigen::Map<Eigen::VectorXd>(fd_data->qvel, n) = image->x.qvel;
  Eigen::Map<Eigen::VectorXd>(fd_data->ctrl, m->nu).setZero();
  mj_forward(fd_model.get(), fd_data.get());
  Eigen::VectorXd f(2 * n);
  f << image->x.qvel, Eigen::Map<const Eigen::VectorXd>(fd_data->qacc, n);
  const int j = section.joint;
  const Eigen::MatrixXd dP = phi - f * phi.row(j) / f[j];

  const SectionCoordinates coords{n, section, opt.full};
  if (opt.full) return dP;
  Eigen::MatrixXd A(coords.size(), coords.size());
  for (int r = 0, rr = 0; r < 2 * n; ++r) {
    if (r == j) continue;
    for (int c = 0, cc = 0; c < 2 * n; ++c) {
      if (c == j) continue;
      A(rr, cc++) = dP(r, c);
    }
    ++rr;
  }
  return A;
}

nlohmann::json PoincareLinearization::to_json() const {
  nlohmann::json j;
  j["coordinates"] = coords.names();
  j["A"] = matrix_json(A);
  j["B"] = matrix_json(B);
  j["input_steps"] = vector_json(input_steps);
  j["eigenvalues"] = eigenvalues_json(A);
  j["return_time"] = return_time;
  j["tau"] = tau;
  return j;
}

nlohmann::json linearize_json(const mjModel* m, const Section& section, const Eigen::VectorXd& x,
                              const LinearizeOptions& options, bool variational) {
  const PoincareLinearization lin = linearize_poincare_map(m, section, x, options);
  nlohmann::json j = lin.to_json();
  if (variational) {
    const Eigen::MatrixXd Av = variational_poincare_jacobian(m, section, x, options);
    j["A_variational"] = matrix_json(Av);
    j["relative_difference"] = (Av - lin.A).norm() / lin.A.norm();
  }
  return j;
}

const CommandDoc& linearize_doc() {
  static const CommandDoc doc{
      "linearize",
      "finite-difference Jacobians A, B of the Poincare map at a section state",
      {{"model", "the robot (or scenario) MJCF file"},
       {"state", "the section state q1..qn, qd1..qdn [rad, rad/s]"},
       {"tau", fmt::format("pulse length [s], from one model timestep to {} s and shorter than "
                           "the return time (default: {} model timesteps, 5 ms at 1 ms)",
                           kMaxPulse, kPulseSteps)},
       {"input_step", "input difference [N m] (at most half the actuator's room)"},
       {"full", "keep q1 (the paper's 2n coordinates) instead of the 2n-1 section coordinates"},
       {"threads", fmt::format("rollout threads, at most {} (0: one per core)", max_threads())},
       {"variational",
        "also the variational A (per-step transition Jacobians) and its difference from A"}}};
  return doc;
}

}  // namespace gymsim
