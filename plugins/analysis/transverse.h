// The motion across a periodic orbit, linearised along it: what a feedback acting at every model
// step needs to steer a chain toward the orbit (a limit cycle of the free chain: paper 1's giant
// swing), where the Poincare map's A and B (linearize.h) see one crossing per revolution.
//
// The orbit is sampled at the start of every model step over one revolution from the section,
// x*_i at t_i = i h, i = 0..N (the last step shortened to end on the section again, x*_N = x*_0
// up to the orbit's residual). With q1 as the phase (it grows monotonically over a giant swing:
// checked), the transverse coordinates of a state x at sample i are
//
//   e = Pi_i (x - x*_i),   Pi_i = S (I - f_i e_1' / f_i[q1])
//
// with f_i = dx/dt on the orbit (MuJoCo's qacc there) and S dropping q1: the offset from the
// orbit with the part along the flow that changes q1 taken out, i.e. measured in the hyperplane
// q1 = q1*_i (Manchester, "Transverse dynamics and regions of stability for nonlinear hybrid
// limit cycles", IFAC 2011: moving Poincare sections). One model step with the joint torques u
// held over it, linearised about the orbit:
//
//   e_{i+1} = A_i e_i + B_i u,   A_i = Pi_{i+1} Phi_i E,   B_i = Pi_{i+1} Gamma_i
//
// (Phi_i, Gamma_i: d x_{i+1} / d(x_i, u) by central differences of the step; E maps e to x with
// dq1 = 0). The product A_{N-1} ... A_0 is the Poincare map's Jacobian in the section coordinates
// (q2..qn, qd1..qdn) and B's columns carry the input of every step (tests/transverse_test.cc).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "plugins/analysis/periodic_orbit.h"
#include "plugins/mujoco/chain.h"

namespace gymsim {

struct TransverseLinearization {
  int n = 0;                             // links
  std::vector<double> phase;             // q1*_i, increasing (or, reversed, decreasing), N + 1
  std::vector<Eigen::VectorXd> x;        // x*_i = (q, qd), N + 1
  std::vector<Eigen::MatrixXd> project;  // Pi_i, (2n - 1) x 2n, N + 1
  std::vector<Eigen::MatrixXd> A, B;     // N each: (2n - 1) square, (2n - 1) x (n - 1)

  size_t size() const { return A.size(); }  // N, the steps of a revolution
  // The sample whose step holds the phase of q1 (any revolution): the largest i < N with
  // q1*_i <= q1 (mod 2 pi), for an orbit crossed increasing.
  size_t index(double q1) const;
  // e of the state (qpos, qvel) at sample i (its q1 taken as the nearest to q1*_i mod 2 pi)
  Eigen::VectorXd error(size_t i, const Eigen::VectorXd& qpos, const Eigen::VectorXd& qvel) const;
};

// Throws std::runtime_error when the orbit does not come back to the section within twice its
// period, or when q1 does not move monotonically along it (|qd1| below 1e-3 rad/s somewhere: no
// phase), std::invalid_argument for a model that is not smooth (chain.h: require_smooth).
// `interrupt` is polled before every step it simulates (base/progress.h).
TransverseLinearization transverse_linearization(const mjModel* m, const ChainInfo& chain,
                                                 const PeriodicOrbit& orbit,
                                                 const Interrupt& interrupt = {});

}  // namespace gymsim
