// What gymsim needs to know about a robot: it must be a planar chain of hinges, passive at the
// first joint, with motors (mujoco/actuation.h: any gear, limits, several per joint) on each
// other joint. Passive forces (damping, armature, springs) are part of the dynamics every law
// and analysis uses; constraints that make the motion non-smooth (contacts, joint limits,
// friction loss, equality constraints) are listed by nonsmooth_constraints().
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "plugins/mujoco/model_builder.h"

namespace gymsim {

struct ChainInfo {
  int n = 0;                         // links = nq = nv = njnt
  Eigen::Vector3d axis;              // the common hinge axis, world frame
  Eigen::VectorXd u_lower, u_upper;  // joint torque range of q2..qn [N m] (±inf: none)
  bool u_limited = false;            // some range is finite
  Convention convention;  // gymnast: the straight chain at q = 0 nearer hanging than upright
                          // (|top_angle| >= pi/2), else chain
  double top_angle = 0;   // q1 of the straight handstand, from the geometry: the centre of mass
                          // straight above the pivot (-pi for a gymnast that hangs at q = 0, 0
                          // for an upright chain; other angles when the first link is rotated)
  double gravity = 0;     // |g| [m/s^2]
  double total_mass = 0;  // [kg]
  double reach = 0;       // sum of link lengths (pivot to tip, straight) [m]
};

// Checks the model and describes it; throws std::invalid_argument saying which
// rule it breaks ("not a chain of hinges: joint 2 is a slide joint", ...).
ChainInfo inspect_chain(const mjModel* m);

// The toes: the far end of the chain, a point fixed on the last link, in that body's frame.
// The end of the last link's capsules, cylinders and boxes farthest from its joint (along each
// one's long axis); a link without such a geom: its joint plus twice its centre of mass offset
// (the end ChainInfo::reach measures to).
Eigen::Vector3d toes_in_last_body(const mjModel* m);
// where that point is at the kinematics in d (after mj_kinematics), world frame
Eigen::Vector3d toes_position(const mjModel* m, const mjData* d, const Eigen::Vector3d& toes);

// A law's own torque limit `u_max` (0: none) must lie inside every actuator's range, or it
// would never act; throws FieldError (`field`) otherwise.
void check_input_limit(const ChainInfo& chain, double u_max, const std::string& field);

// What can make the motion non-smooth, one line each ("contacts can act between geoms 'tip'
// and 'floor'", "joint 2 has a range limit", ...); empty for a smooth chain. MuJoCo simulates
// them; the Poincaré map is then not differentiable, so shooting and the section designs refuse
// such a model (require_smooth).
std::vector<std::string> nonsmooth_constraints(const mjModel* m);

// Throws std::invalid_argument "`what` needs a smooth model: ..." naming the first such
// constraint.
void require_smooth(const mjModel* m, const std::string& what);

}  // namespace gymsim
