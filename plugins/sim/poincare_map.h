// The Poincaré map with a pulse input (paper 1, eq. 12 and 23):
//
//   P(x0, u0): from x0 on the section, hold u = u0 on [t0, t0 + tau] (the pulse
//   ends exactly, on a fractional step), then run free to the next crossing.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>

#include "plugins/sim/simulator.h"

namespace gymsim {

struct PoincareImage {
  Crossing x;       // the next crossing (x.t = return time from t0 = 0)
  double time = 0;  // return time T(x0) [s]
};

struct PoincareMapOptions {
  double max_time = 20;  // no crossing by then: no image [s]
  double min_time = 0;   // crossings before this are passed over (a start off the section) [s]
  std::function<void(const Simulator&)> after_step;  // called after every step (variational route)
};

// Runs on `sim` (its section defines P). Returns nothing if the trajectory does
// not come back within max_time or diverges. An empty u0 or tau = 0 means no pulse.
std::optional<PoincareImage> poincare_map(Simulator& sim, const Eigen::VectorXd& qpos,
                                          const Eigen::VectorXd& qvel,
                                          const Eigen::VectorXd& u0 = {}, double tau = 0,
                                          const PoincareMapOptions& options = {});

}  // namespace gymsim
