#include "plugins/control/ddfc/ddfc_capture.h"

#include <cmath>

#include "plugins/base/field_error.h"

namespace gymsim {

double DdfcCaptureDesign::distance(const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) const {
  return orbit.error(orbit.index(qpos[0]), qpos, qvel).norm();
}

nlohmann::json DdfcCaptureDesign::to_json() const {
  return {{"q", q},
          {"r", r},
          {"steps_per_revolution", orbit.size()},
          {"riccati_sweeps", lqr.sweeps},
          {"spectral_radius", lqr.spectral_radius}};
}

std::shared_ptr<const DdfcCaptureDesign> design_capture(const mjModel* m, const ChainInfo& chain,
                                                        const PeriodicOrbit& orbit, double q,
                                                        double r, const Interrupt& interrupt) {
  if (!(q > 0) || !std::isfinite(q)) throw FieldError("capture_q", "must be > 0");
  if (!(r > 0) || !std::isfinite(r)) throw FieldError("capture_r", "must be > 0");
  auto d = std::make_shared<DdfcCaptureDesign>();
  d->q = q;
  d->r = r;
  d->orbit = transverse_linearization(m, chain, orbit, interrupt);
  // the weights per second of motion: each step's share of them
  const double h = m->opt.timestep;
  const Eigen::Index dim = 2 * chain.n - 1, nu = chain.n - 1;
  d->lqr = periodic_lqr(d->orbit.A, d->orbit.B, q * h * Eigen::MatrixXd::Identity(dim, dim),
                        r * h * Eigen::MatrixXd::Identity(nu, nu), interrupt);
  return d;
}

DdfcCaptureLaw::DdfcCaptureLaw(std::shared_ptr<const DdfcCaptureDesign> design,
                               Eigen::VectorXd lower, Eigen::VectorXd upper)
    : design_(std::move(design)), lower_(std::move(lower)), upper_(std::move(upper)) {}

void DdfcCaptureLaw::at_step(const StepState& s, StepCommand& out) {
  const TransverseLinearization& o = design_->orbit;
  const size_t i = o.index(s.qpos[0]);
  out.u = (design_->lqr.K[i] * o.error(i, s.qpos, s.qvel)).cwiseMax(lower_).cwiseMin(upper_);
  out.stop.clear();
}

}  // namespace gymsim
