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
//
// At one qd1 a chain can have several such orbits: the straight-body giant swing, where the
// joints bend little, and wilder ones (a gymnast's legs whipping round at 15 rad/s). Without a
// guess every seed is solved, and the orbit returned is the one with the least relative joint
// motion (the joints' travel per radian of the bar's: the giant swing users mean); the others
// found are listed with it.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "plugins/base/command_doc.h"
#include "plugins/base/progress.h"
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
  int grid_points = 441;     // the grid's points (per axis: their (n-1)-th root)
  int threads = 0;           // for the grid and the seeds' Newton (0: one per core)
  double max_time = 10;      // a half revolution longer than this counts as a miss [s]
  // the same for the grid's points [s]: a giant swing's takes ~0.35 s, and a point that does
  // not reach the bottom soon is no seed (where none does, the grid is tried with max_time)
  double grid_max_time = 1.0;
  double return_tol = 1e-6;  // |P(x0) - x0| above this: no periodic orbit (on this model)
  bool name_nearest = true;  // without a guess, an error names the nearest qd1 with an orbit
  Interrupt interrupt;       // polled before every step of every half revolution; empty: never
};

struct PeriodicOrbit {
  Eigen::VectorXd x0;   // (q, qd) at the handstand, 2n
  double period = 0;    // one revolution, section to section, simulated [s]
  double residual = 0;  // |P(x0) - x0| for one full revolution
  double boundary = 0;  // max |q2..qn| at the bottom (what Newton drove to zero) [rad]
  int iterations = 0;   // Newton iterations
  // the relative joint motion: the joints' total travel over the revolution (the sum over
  // q2..qn of the integral of |qd_j|) per radian of q1's, 2 pi
  double joint_motion = 0;
  Eigen::VectorXcd multipliers;  // of the Poincare map there (add_multipliers; empty: not asked)
  // the other symmetric orbits at this qd1 that the seeds led to, the least joint motion first
  // (empty with a guess)
  struct Other {
    Eigen::VectorXd x0;
    double period = 0, residual = 0, joint_motion = 0;
    Eigen::VectorXcd multipliers;
  };
  std::vector<Other> others;

  // what `gymsim shoot` prints: x0, period, residual, boundary_residual, iterations,
  // joint_motion, multipliers (when computed), others (x0, period, residual, joint_motion and
  // multipliers of each)
  nlohmann::json to_json() const;
};

// Throws std::runtime_error when no seed converges (with the best |F| reached), or when the
// solution does not come back to itself after a full revolution within return_tol (with the
// residual and,
// where the free motion gains or loses energy, by how much per revolution: joint damping or
// Euler's integration leave no periodic orbit of the free motion); without a guess either error
// names the nearest qd1, within 4 rad/s, with an orbit (ShootOptions::name_nearest). Throws
// std::invalid_argument for a model with contacts or limits (chain.h: require_smooth).
PeriodicOrbit find_symmetric_orbit(const mjModel* m, const ChainInfo& chain, double qd1,
                                   const ShootOptions& options = {});

// The multipliers of each orbit of `orbit` (its own and its others'): the eigenvalues of the
// Poincare map's Jacobian in the section coordinates, largest modulus first.
void add_multipliers(const mjModel* m, const ChainInfo& chain, PeriodicOrbit& orbit,
                     const Interrupt& interrupt = {});

// What `gymsim shoot` prints: the orbit (find_symmetric_orbit) with its multipliers and the
// others', as JSON.
nlohmann::json shoot_json(const mjModel* m, const ChainInfo& chain, double qd1,
                          const ShootOptions& options);

// shoot: model, qd1, guess, tol (ShootOptions::return_tol)
const CommandDoc& shoot_doc();

}  // namespace gymsim
