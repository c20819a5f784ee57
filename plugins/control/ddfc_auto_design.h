// ddfc.design = auto: a DDFC design for robots the paper never saw, chosen on the nonlinear
// closed loop.
//
// The orbit and A, B are found once (a projected design, control/ddfc_design.h); then twelve
// candidate gains (radial to 0.8 and 0.9, LQR with R = 1e-4 I and 1e-6 I, each with epsilon
// 0.5, 1 and 2) are each run from two starts: 0.01 off the orbit in every section coordinate
// but q1, and the scenario's own start. The fastest candidate that converges (step_norm <
// 1e-8) from both within `trial.duration` wins; ties go to the smaller peak input. The notes
// list every candidate tried.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "plugins/base/progress.h"
#include "plugins/control/ddfc_design.h"
#include "plugins/mujoco/chain.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// The closed-loop trials of the candidates: the scenario's start and the run's duration.
struct DdfcTrial {
  Eigen::VectorXd qpos0, qvel0;  // the scenario's own start
  double duration = 10;          // duration = 10: simulated time of each trial run [s]
};

// `user` gives mu, tau, u_max, force, lqr_q and the orbit's qd1 and guess; notify gets one
// line per candidate.
// Throws std::runtime_error when no candidate converges (listing them all).
DdfcDesign design_ddfc_auto(const mjModel* m, const ChainInfo& chain, const Section& section,
                            const DdfcSettings& user, const DdfcTrial& trial,
                            const Notify& notify = {});

}  // namespace gymsim
