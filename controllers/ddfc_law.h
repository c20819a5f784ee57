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
// x(k) is the k-th section state; u(k) is held for tau after the crossing (the
// plugin's job). The controller state is explicit: the caller owns DdfcLawState
// and passes it in and out, so nothing is hidden between crossings.
#pragma once

#include <Eigen/Core>

#include "controllers/ddfc.h"

namespace gymsim {

struct DdfcLawState {
  Eigen::VectorXd xhat;      // controller state (size of Ahat); zero at start
  Eigen::VectorXd previous;  // x(k-1); empty before the first crossing
};

struct DdfcLawOutput {
  Eigen::VectorXd u;      // input to hold [N m]
  Eigen::VectorXd y;      // the law's y(k); empty at the first crossing
  double difference = 0;  // |x(k) - x(k-1)|, what epsilon is compared with
  bool active = false;
  bool saturated = false;
};

class DdfcLaw {
 public:
  // projection: d x nx (d = rows of Dhat's columns); epsilon > 0; u_max >= 0
  // (0: no limit; otherwise each input is clipped to [-u_max, u_max]).
  // Throws std::invalid_argument on inconsistent sizes or values.
  DdfcLaw(DdfcCompensator controller, Eigen::MatrixXd projection, double epsilon, double u_max = 0);

  DdfcLawState initial_state() const;
  // One crossing: x(k) in section coordinates; updates `state`.
  DdfcLawOutput step(const Eigen::VectorXd& x, DdfcLawState& state) const;

  const DdfcCompensator& controller() const { return c_; }
  double epsilon() const { return epsilon_; }

 private:
  DdfcCompensator c_;
  Eigen::MatrixXd projection_;
  double epsilon_, u_max_;
};

}  // namespace gymsim
