// What gymsim needs to know about a robot: it must be a planar chain of hinges,
// passive at the first joint, with one gear-1 motor on each other joint.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plugins/mujoco/model_builder.h"

namespace gymsim {

struct ChainInfo {
  int n = 0;                  // links = nq = nv = njnt
  Eigen::Vector3d axis;       // the common hinge axis, world frame
  std::vector<int> actuator;  // actuator id of joint i (-1 for the passive q1)
  Convention convention;      // from the centre of mass at q = 0 (below the pivot: gymnast)
  double top_angle = 0;       // q1 of the straight handstand (-pi gymnast, 0 chain)
  double gravity = 0;         // |g| [m/s^2]
  double total_mass = 0;      // [kg]
  double reach = 0;           // sum of link lengths (pivot to tip, straight) [m]
};

// Checks the model and describes it; throws std::invalid_argument saying which
// rule it breaks ("not a chain of hinges: joint 2 is a slide joint", ...).
ChainInfo inspect_chain(const mjModel* m);

}  // namespace gymsim
