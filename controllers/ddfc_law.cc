#include "controllers/ddfc_law.h"

#include <cmath>
#include <stdexcept>

#include "controllers/field_error.h"

namespace gymsim {

DdfcLaw::DdfcLaw(DdfcCompensator controller, Eigen::MatrixXd projection, double epsilon,
                 double u_max, std::optional<DdfcFastStage> fast)
    : c_(std::move(controller)),
      projection_(std::move(projection)),
      epsilon_(epsilon),
      u_max_(u_max),
      fast_(std::move(fast)) {
  const Eigen::Index nh = c_.Ahat.rows(), m = c_.Chat.rows(), d = c_.Dhat.cols();
  const auto fits = [&](const DdfcCompensator& c) {
    return c.Ahat.rows() == nh && c.Ahat.cols() == nh && c.Bhat.rows() == nh &&
           c.Bhat.cols() == d && c.Chat.rows() == m && c.Chat.cols() == nh && c.Dhat.rows() == m &&
           c.Dhat.cols() == d;
  };
  if (!fits(c_) || (fast_ && !fits(fast_->controller)))
    throw std::invalid_argument("DdfcLaw: controller matrices have inconsistent sizes");
  if (fast_ && fast_->projection.size() == 0) fast_->projection = projection_;
  if (fast_ && (fast_->projection.rows() != d || fast_->projection.cols() != projection_.cols()))
    throw std::invalid_argument("DdfcLaw: the fast stage's projection has the wrong size");
  if (fast_ && !(fast_->below > 0 && fast_->below <= fast_->leave && std::isfinite(fast_->leave)))
    throw std::invalid_argument("DdfcLaw: the fast stage needs 0 < below <= leave");
  if (fast_ && fast_->controller.mu != c_.mu)
    throw std::invalid_argument("DdfcLaw: both stages must have the same mu");
  if (projection_.rows() != d)
    throw std::invalid_argument("DdfcLaw: projection must have as many rows as y");
  if (!(epsilon_ > 0) || !std::isfinite(epsilon_)) throw FieldError("epsilon", "must be > 0");
  if (!(u_max_ >= 0) || !std::isfinite(u_max_)) throw FieldError("u_max", "must be >= 0");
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
  const Eigen::VectorXd dx = x - state.previous;
  out.difference = dx.norm();
  state.previous = x;
  if (!(out.difference < epsilon_)) {  // outside the capture region: off, and reset
    out.y = c_.mu * projection_ * dx;
    state.xhat.setZero();
    state.stage = 0;
    return out;
  }
  if (fast_) {  // the schedule: fast once below `below`, until `leave`
    state.stage = out.difference < (state.stage == 1 ? fast_->leave : fast_->below) ? 1 : 0;
    // and only where its pulse fits within u_max: a clipped fast pulse is no longer the linear
    // law it was designed as
    if (state.stage == 1 && u_max_ > 0) {
      const DdfcCompensator& f = fast_->controller;
      const Eigen::VectorXd u = f.Chat * state.xhat + f.Dhat * (f.mu * fast_->projection * dx);
      if (u.cwiseAbs().maxCoeff() > u_max_) state.stage = 0;
    }
  }
  const bool fast = state.stage == 1;
  const DdfcCompensator& c = fast ? fast_->controller : c_;
  out.y = c.mu * (fast ? fast_->projection : projection_) * dx;  // eq. (24)
  out.active = true;
  out.stage = state.stage;
  out.u = c.Chat * state.xhat + c.Dhat * out.y;
  state.xhat = c.Ahat * state.xhat + c.Bhat * out.y;
  if (u_max_ > 0 && out.u.cwiseAbs().maxCoeff() > u_max_) {
    out.u = out.u.cwiseMax(-u_max_).cwiseMin(u_max_);
    out.saturated = true;
  }
  return out;
}

}  // namespace gymsim
