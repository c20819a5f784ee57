// The runtime law of dynamic delayed feedback control (paper 1, eq. 24):
//
//   y(k)     = mu * P (x(k) - x(k-1))          (P: projection onto the design
//                                              coordinates; identity in the paper)
//   if |x(k) - x(k-1)| < epsilon:               (the paper's |y|: the capture test
//                                              uses the whole difference, so epsilon
//                                              means the same with or without P)
//     u(k)     = Chat xhat(k) + Dhat y(k)
//     xhat(k+1) = Ahat xhat(k) + Bhat y(k)
//   else: u(k) = 0 and xhat(k+1) = 0
//
// A gain schedule (optional, docs/ddfc.md "Fast capture within 100 N m"): a second compensator
// of the same form, designed for faster multipliers, takes over once |x(k) - x(k-1)| < `below`
// and keeps the state until the difference reaches `leave` (hysteresis), at crossings where its
// pulse fits within u_max. The law is still delayed feedback on x(k) - x(k-1); only its gains
// depend on how far the motion is from repeating. xhat carries over a change of stage: with
// Ahat = S B K and Bhat = S B Dhat in both stages (ddfc_general) it estimates the same offset
// from the orbit for either, while a reset to zero hands the larger gains the whole offset at
// once (measured: ten starts of case I converge 1.6-10.5 s later with the reset).
//
// x(k) is the k-th section state; u(k) is held for tau after the crossing (the
// plugin's job). The controller state is explicit: the caller owns DdfcLawState
// and passes it in and out, so nothing is hidden between crossings.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "controllers/ddfc.h"

namespace gymsim {

struct DdfcLawState {
  Eigen::VectorXd xhat;      // controller state (size of Ahat); zero at start
  Eigen::VectorXd previous;  // x(k-1); empty before the first crossing
  int stage = 0;             // 0: the capture compensator, 1: the schedule's fast one
};

// The schedule's second stage: `controller` acts while the difference stays below `leave`,
// once it has fallen below `below` (0 < below <= leave), on y = mu projection (x(k) - x(k-1))
// (projection empty: the capture stage's; a stage designed at another orbit has its own).
struct DdfcFastStage {
  DdfcCompensator controller;
  Eigen::MatrixXd projection;
  double below = 0, leave = 0;
};

struct DdfcLawOutput {
  Eigen::VectorXd u;      // input to hold [N m]
  Eigen::VectorXd y;      // the law's y(k); empty at the first crossing
  double difference = 0;  // |x(k) - x(k-1)|, what epsilon is compared with
  bool active = false;
  bool saturated = false;
  int stage = 0;  // the stage that acted (0 when off)
};

class DdfcLaw {
 public:
  // projection: d x nx (d = rows of Dhat's columns); epsilon > 0; u_max >= 0
  // (0: no limit; otherwise each input is clipped to [-u_max, u_max]).
  // Throws std::invalid_argument on inconsistent sizes or values.
  DdfcLaw(DdfcCompensator controller, Eigen::MatrixXd projection, double epsilon, double u_max = 0,
          std::optional<DdfcFastStage> fast = std::nullopt);

  DdfcLawState initial_state() const;
  // One crossing: x(k) in section coordinates; updates `state`.
  DdfcLawOutput step(const Eigen::VectorXd& x, DdfcLawState& state) const;

  const DdfcCompensator& controller() const { return c_; }
  double epsilon() const { return epsilon_; }
  bool scheduled() const { return fast_.has_value(); }
  const Eigen::MatrixXd& projection() const { return projection_; }
  double u_max() const { return u_max_; }

 private:
  DdfcCompensator c_;
  Eigen::MatrixXd projection_;
  double epsilon_, u_max_;
  std::optional<DdfcFastStage> fast_;
};

}  // namespace gymsim
