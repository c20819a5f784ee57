#include "controllers/ddfc_law.h"

#include <cmath>
#include <stdexcept>

namespace gymsim {

DdfcLaw::DdfcLaw(DdfcCompensator controller, Eigen::MatrixXd projection, double epsilon,
                 double u_max)
    : c_(std::move(controller)),
      projection_(std::move(projection)),
      epsilon_(epsilon),
      u_max_(u_max) {
  const Eigen::Index nh = c_.Ahat.rows(), m = c_.Chat.rows(), d = c_.Dhat.cols();
  if (c_.Ahat.cols() != nh || c_.Bhat.rows() != nh || c_.Bhat.cols() != d || c_.Chat.cols() != nh ||
      c_.Dhat.rows() != m) {
    throw std::invalid_argument("DdfcLaw: controller matrices have inconsistent sizes");
  }
  if (projection_.rows() != d)
    throw std::invalid_argument("DdfcLaw: projection must have as many rows as y");
  if (!(epsilon_ > 0) || !std::isfinite(epsilon_))
    throw std::invalid_argument("DdfcLaw: epsilon must be > 0");
  if (!(u_max_ >= 0) || !std::isfinite(u_max_))
    throw std::invalid_argument("DdfcLaw: u_max must be >= 0");
  if (std::abs(c_.mu) != 1) throw std::invalid_argument("DdfcLaw: mu must be 1 or -1");
}

DdfcLawState DdfcLaw::initial_state() const { return {Eigen::VectorXd::Zero(c_.Ahat.rows()), {}}; }

DdfcLawOutput DdfcLaw::step(const Eigen::VectorXd& x, DdfcLawState& state) const {
  if (x.size() != projection_.cols())
    throw std::invalid_argument("DdfcLaw::step: x has the wrong size");
  DdfcLawOutput out;
  out.u = Eigen::VectorXd::Zero(c_.Chat.rows());
  if (state.previous.size() == 0) {  // no x(k-1) yet: no y(k)
    state.previous = x;
    state.xhat.setZero();
    return out;
  }
  out.y = c_.mu * projection_ * (x - state.previous);  // eq. (24)
  out.difference = (x - state.previous).norm();
  state.previous = x;
  if (!(out.difference < epsilon_)) {  // outside the capture region: off, and reset
    state.xhat.setZero();
    return out;
  }
  out.active = true;
  out.u = c_.Chat * state.xhat + c_.Dhat * out.y;
  state.xhat = c_.Ahat * state.xhat + c_.Bhat * out.y;
  if (u_max_ > 0 && out.u.cwiseAbs().maxCoeff() > u_max_) {
    out.u = out.u.cwiseMax(-u_max_).cwiseMin(u_max_);
    out.saturated = true;
  }
  return out;
}

}  // namespace gymsim
