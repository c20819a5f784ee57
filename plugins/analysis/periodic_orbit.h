// Symmetric periodic giant swings by shooting (paper 1, eq. 4).
//
// The free chain is reversible: (q, qd, t) -> (-q, qd, -t) maps solutions to
// solutions, and its fixed set is q = 0 (mod 2 pi in q1). A solution that starts
// in the straight handstand (q1 = top, q2..qn = 0) and is straight again at the
// bottom (q1 = top + pi, q2..qn = 0) is therefore periodic with period twice that
// half revolution. So the boundary conditions (4) reduce to n-1 equations
//   F(qd2..qdn) = (q2..qn) at the first crossing of q1 = top + pi  =  0
// in the n-1 unknown initial velocities, for the given qd1. Newton's method with
// a central-difference Jacobian and a backtracking line search solves them;
// without a guess, a coarse grid of seeds is tried best-first.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>

#include "plugins/base/command_doc.h"
#include "plugins/mujoco/chain.h"

namespace gymsim {

struct ShootOptions {
  // (qd2..qdn) [rad/s]: Newton's start. Without it, a grid over
  // [-search_range, search_range]^(n-1) chooses seeds.
  std::optional<Eigen::VectorXd> guess;
  double search_range = 25;  // [rad/s]
  double tolerance = 1e-12;  // max |q2..qn| at the bottom [rad]
  int max_iterations = 40;   // Newton iterations per seed
  int max_seeds = 8;         // grid seeds tried, best first
  double max_time = 10;      // a half revolution longer than this counts as a miss [s]
  double return_tol = 1e-6;  // |P(x0) - x0| above this: no periodic orbit (on this model)
};

struct PeriodicOrbit {
  Eigen::VectorXd x0;   // (q, qd) at the handstand, 2n
  double period = 0;    // one revolution, section to section, simulated [s]
  double residual = 0;  // |P(x0) - x0| for one full revolution
  double boundary = 0;  // max |q2..qn| at the bottom (what Newton drove to zero) [rad]
  int iterations = 0;   // Newton iterations

  // what `gymsim shoot` prints: x0, period, residual, boundary_residual, iterations
  nlohmann::json to_json() const;
};

// Throws std::runtime_error when no seed converges (with the best |F| reached), or when the
// solution does not come back to itself after a full revolution within return_tol (with the
// residual and, where the free motion gains or loses energy, by how much per revolution: joint
// damping or Euler's integration leave no periodic orbit of the free motion). Throws
// std::invalid_argument for a model with contacts or limits (chain.h: require_smooth).
PeriodicOrbit find_symmetric_orbit(const mjModel* m, const ChainInfo& chain, double qd1,
                                   const ShootOptions& options = {});

// shoot: model, qd1, guess, tol (ShootOptions::return_tol)
const CommandDoc& shoot_doc();

}  // namespace gymsim
