// A body's mass, centre of mass and principal moments of inertia, read from a compiled model and
// written back as the compiler would have made them from an edited <inertial>.
//
// MuJoCo 2.2 derives constants from these numbers at compile time. set_body_inertias writes
// body_mass, body_ipos and body_inertia, sets body_sameframe (and geom_/site_sameframe of the
// body's geoms and sites: a frame equal to the inertial frame) as the compiler does, and calls
// mj_setConst, which recomputes body_subtreemass, dof_M0, body_invweight0, dof_invweight0,
// tendon_invweight0, actuator_acc0, the camera and light offsets from the centre of mass and
// the statistics (stat.meanmass, meaninertia, meansize, extent, center). A statistic the file
// gave itself in <statistic> (one mj_setConst would not reproduce on the model as loaded) is
// kept, as the compiler keeps it. The principal axes (body_iquat) stay the model's.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <map>

namespace gymsim {

struct BodyInertia {
  double mass = 0;          // [kg]
  Eigen::Vector3d com;      // centre of mass in the body frame [m] (body_ipos)
  Eigen::Vector3d inertia;  // principal moments about the centre of mass [kg m^2] (body_inertia)
};

BodyInertia body_inertia(const mjModel* m, int body);

// Writes each body's values (by body id, not the world) and recomputes what MuJoCo derives from
// them. The values must be what MuJoCo's compiler accepts for a moving body (mass and moments at
// least mjMINVAL, I1 + I2 >= I3 in every order); the caller checks them.
void set_body_inertias(mjModel* m, const std::map<int, BodyInertia>& bodies);

}  // namespace gymsim
