#include "plugins/mujoco/chain.h"

#include <cmath>
#include <stdexcept>

#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {
namespace {

[[noreturn]] void reject(const std::string& why) {
  throw std::invalid_argument("not a planar chain of hinges with a passive first joint: " + why);
}

}  // namespace

ChainInfo inspect_chain(const mjModel* m) {
  ChainInfo info;
  const int n = m->njnt;
  if (n < 2) reject("it has " + std::to_string(n) + " joint(s), at least 2 are needed");
  if (m->nq != n || m->nv != n) reject("nq and nv must equal the number of joints");
  if (m->nbody != n + 1) reject("every body but the world must carry exactly one hinge");
  for (int j = 0; j < n; ++j) {
    const std::string name = "joint " + std::to_string(j + 1);
    if (m->jnt_type[j] != mjJNT_HINGE) reject(name + " is not a hinge");
    const int body = m->jnt_bodyid[j];
    if (body != j + 1) reject(name + " is not on body " + std::to_string(j + 1));
    if (m->body_parentid[body] != j)
      reject("body " + std::to_string(body) + " is not a child of body " + std::to_string(j));
    if (m->body_jntnum[body] != 1)
      reject("body " + std::to_string(body) + " has more than one joint");
  }

  // the axes, in the world frame at q = 0, must all be one axis, perpendicular to gravity
  DataPtr d = make_data(m);
  mj_forward(m, d.get());
  Eigen::Vector3d axis(d->xaxis[0], d->xaxis[1], d->xaxis[2]);
  for (int j = 1; j < n; ++j) {
    Eigen::Vector3d a(d->xaxis[3 * j], d->xaxis[3 * j + 1], d->xaxis[3 * j + 2]);
    if ((a - axis).norm() > 1e-9)
      reject("joint " + std::to_string(j + 1) + "'s axis differs from joint 1's");
  }
  Eigen::Vector3d g(m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  if (g.norm() > 0 && std::abs(axis.dot(g)) > 1e-9 * g.norm()) {
    reject("the hinge axis is not horizontal (the chain does not move in a vertical plane)");
  }

  // actuators: none on q1, one gear-1 motor on each other joint
  info.actuator.assign(n, -1);
  if (m->nu != n - 1)
    reject("it needs " + std::to_string(n - 1) + " actuators, one per joint q2..qn, and has " +
           std::to_string(m->nu));
  for (int a = 0; a < m->nu; ++a) {
    const int j = m->actuator_trnid[2 * a];
    if (m->actuator_trntype[a] != mjTRN_JOINT)
      reject("actuator " + std::to_string(a) + " does not act on a joint");
    if (j == 0)
      reject("the first joint must be passive, but actuator " + std::to_string(a) + " drives it");
    if (info.actuator[j] != -1) reject("joint " + std::to_string(j + 1) + " has two actuators");
    const bool motor =
        m->actuator_dyntype[a] == mjDYN_NONE && m->actuator_gaintype[a] == mjGAIN_FIXED &&
        m->actuator_biastype[a] == mjBIAS_NONE && m->actuator_gainprm[a * mjNGAIN] == 1;
    if (!motor || m->actuator_gear[6 * a] != 1) {
      reject("actuator " + std::to_string(a) + " is not a plain motor of gear 1");
    }
    info.actuator[j] = a;
  }

  info.n = n;
  info.axis = axis;
  info.gravity = g.norm();
  for (int b = 1; b <= n; ++b) info.total_mass += m->body_mass[b];
  // centre of mass of the straight chain relative to the pivot, along gravity
  const Eigen::Vector3d pivot(d->xanchor[0], d->xanchor[1], d->xanchor[2]);
  const Eigen::Vector3d com(d->subtree_com[3], d->subtree_com[4], d->subtree_com[5]);
  const Eigen::Vector3d down =
      g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d(0, 0, -1);
  info.convention = (com - pivot).dot(down) > 0 ? Convention::gymnast : Convention::chain;
  info.top_angle = info.convention == Convention::gymnast ? -M_PI : 0.0;
  // reach: pivot to the far end of the last link's geoms is not defined in general;
  // use the distance from the pivot to the last joint plus twice its centre of mass offset
  const Eigen::Vector3d last(d->xanchor[3 * (n - 1)], d->xanchor[3 * (n - 1) + 1],
                             d->xanchor[3 * (n - 1) + 2]);
  const Eigen::Vector3d last_com(d->xipos[3 * n], d->xipos[3 * n + 1], d->xipos[3 * n + 2]);
  info.reach = (last - pivot).norm() + 2 * (last_com - last).norm();
  return info;
}

}  // namespace gymsim
