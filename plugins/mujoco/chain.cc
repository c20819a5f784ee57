#include "plugins/mujoco/chain.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugins/base/field_error.h"
#include "plugins/mujoco/actuation.h"
#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {
namespace {

[[noreturn]] void reject(const std::string& why) {
  throw std::invalid_argument("not a planar chain of hinges with a passive first joint: " + why);
}

// the first model number that is NaN or infinite, named ("body 2 pos"), or "" if none
std::string non_finite(const mjModel* m) {
  struct Field {
    const char* what;
    const mjtNum* data;
    int count, per;
  };
  const Field fields[] = {{"option gravity", m->opt.gravity, 1, 3},
                          {"body pos", m->body_pos, m->nbody, 3},
                          {"body quat", m->body_quat, m->nbody, 4},
                          {"body ipos", m->body_ipos, m->nbody, 3},
                          {"body iquat", m->body_iquat, m->nbody, 4},
                          {"body mass", m->body_mass, m->nbody, 1},
                          {"body inertia", m->body_inertia, m->nbody, 3},
                          {"joint pos", m->jnt_pos, m->njnt, 3},
                          {"joint axis", m->jnt_axis, m->njnt, 3},
                          {"joint stiffness", m->jnt_stiffness, m->njnt, 1},
                          {"joint springref", m->qpos_spring, m->nq, 1},
                          {"joint damping", m->dof_damping, m->nv, 1},
                          {"joint armature", m->dof_armature, m->nv, 1},
                          {"actuator gear", m->actuator_gear, m->nu, 6},
                          {"actuator ctrlrange", m->actuator_ctrlrange, m->nu, 2},
                          {"actuator forcerange", m->actuator_forcerange, m->nu, 2},
                          {"geom size", m->geom_size, m->ngeom, 3},
                          {"geom pos", m->geom_pos, m->ngeom, 3}};
  for (const Field& f : fields) {
    for (int i = 0; i < f.count * f.per; ++i) {
      if (!std::isfinite(f.data[i]))
        return std::string(f.what) + " of element " + std::to_string(i / f.per);
    }
  }
  return "";
}

// The q1 that turns the straight chain's centre of mass, r from the pivot at q = 0, to straight
// above the pivot: the rotation about the hinge axis from r to `up`, in (-pi, pi]. Within 1e-9
// of 0 or pi it is 0 or -pi exactly (the shipped models, whose first link is not rotated: the
// chain upright at q = 0, the gymnast hanging).
double handstand_angle(const Eigen::Vector3d& r, const Eigen::Vector3d& axis,
                       const Eigen::Vector3d& up) {
  const double angle = std::atan2(axis.dot(r.cross(up)), r.dot(up));
  if (std::abs(angle) < 1e-9) return 0.0;
  if (std::abs(angle) > M_PI - 1e-9) return -M_PI;
  return angle;
}

}  // namespace

ChainInfo inspect_chain(const mjModel* m) {
  // numbers first: MuJoCo compiles NaN and infinities without a word, and a run then diverges at 0
  if (!(m->opt.timestep > 0) || !std::isfinite(m->opt.timestep)) {
    throw std::invalid_argument("the model's timestep must be a positive, finite time [s], it is " +
                                std::to_string(m->opt.timestep));
  }
  const std::string bad = non_finite(m);
  if (!bad.empty()) throw std::invalid_argument("the model has a non-finite number: " + bad);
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

  // actuators: none on q1, at least one motor on each other joint
  const Actuation actuation(m);
  const std::vector<int>& driven = actuation.joints();
  if (!driven.empty() && driven.front() == 0)
    reject("the first joint must be passive, but an actuator drives it");
  for (int j = 1; j < n; ++j) {
    if (std::find(driven.begin(), driven.end(), j) == driven.end())
      reject("joint " + std::to_string(j + 1) + " has no actuator (q2..qn each need a motor)");
  }
  info.u_lower = actuation.lower();
  info.u_upper = actuation.upper();
  info.u_limited = actuation.limited();

  info.n = n;
  info.axis = axis;
  info.gravity = g.norm();
  for (int b = 1; b <= n; ++b) info.total_mass += m->body_mass[b];
  // centre of mass of the straight chain relative to the pivot, along gravity
  const Eigen::Vector3d pivot(d->xanchor[0], d->xanchor[1], d->xanchor[2]);
  const Eigen::Vector3d com(d->subtree_com[3], d->subtree_com[4], d->subtree_com[5]);
  const Eigen::Vector3d down =
      g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d(0, 0, -1);
  info.top_angle = handstand_angle(com - pivot, axis, -down);
  info.convention =
      std::abs(info.top_angle) > M_PI / 2 - 1e-9 ? Convention::gymnast : Convention::chain;
  // reach: pivot to the far end of the last link's geoms is not defined in general;
  // use the distance from the pivot to the last joint plus twice its centre of mass offset
  const Eigen::Vector3d last(d->xanchor[3 * (n - 1)], d->xanchor[3 * (n - 1) + 1],
                             d->xanchor[3 * (n - 1) + 2]);
  const Eigen::Vector3d last_com(d->xipos[3 * n], d->xipos[3 * n + 1], d->xipos[3 * n + 2]);
  info.reach = (last - pivot).norm() + 2 * (last_com - last).norm();
  return info;
}

namespace {

// geoms g1, g2 may collide: MuJoCo's filters (same or welded body, parent and child unless one
// is the world, contype/conaffinity, <exclude>)
bool may_collide(const mjModel* m, int g1, int g2) {
  const int r1 = m->geom_bodyid[g1], r2 = m->geom_bodyid[g2];
  const int b1 = m->body_weldid[r1], b2 = m->body_weldid[r2];
  if (b1 == b2) return false;
  if (!(m->geom_contype[g1] & m->geom_conaffinity[g2]) &&
      !(m->geom_contype[g2] & m->geom_conaffinity[g1]))
    return false;
  const int p1 = m->body_weldid[m->body_parentid[b1]], p2 = m->body_weldid[m->body_parentid[b2]];
  const bool filter_parent = !(m->opt.disableflags & mjDSBL_FILTERPARENT);
  if (filter_parent && b1 != 0 && b2 != 0 && (p1 == b2 || p2 == b1)) return false;
  const int signature = ((std::min(r1, r2) + 1) << 16) + std::max(r1, r2) + 1;
  for (int e = 0; e < m->nexclude; ++e) {
    if (m->exclude_signature[e] == signature) return false;
  }
  return true;
}

std::string geom_name(const mjModel* m, int g) {
  const char* name = mj_id2name(m, mjOBJ_GEOM, g);
  return name ? "'" + std::string(name) + "'" : "#" + std::to_string(g);
}

}  // namespace

void check_input_limit(const ChainInfo& chain, double u_max, const std::string& field) {
  for (Eigen::Index j = 0; u_max > 0 && j < chain.u_lower.size(); ++j) {
    if (u_max <= chain.u_upper[j] && -u_max >= chain.u_lower[j]) continue;
    throw FieldError(field, "= " + std::to_string(u_max) +
                                " N m is beyond the torque range of joint " +
                                std::to_string(j + 2) + " ([" + std::to_string(chain.u_lower[j]) +
                                ", " + std::to_string(chain.u_upper[j]) +
                                "] N m, from the model's gear, ctrlrange and forcerange), so it "
                                "would never act; lower it "
                                "or leave it 0 (the model's own limits then apply)");
  }
}

std::vector<std::string> nonsmooth_constraints(const mjModel* m) {
  std::vector<std::string> out;
  if (m->opt.disableflags & mjDSBL_CONSTRAINT) return out;
  if (!(m->opt.disableflags & mjDSBL_CONTACT)) {
    int pairs = m->npair;
    std::string first = m->npair ? "an explicit contact <pair>" : "";
    for (int g1 = 0; g1 < m->ngeom; ++g1) {
      for (int g2 = g1 + 1; g2 < m->ngeom; ++g2) {
        if (!may_collide(m, g1, g2)) continue;
        if (pairs++ == 0) first = "geoms " + geom_name(m, g1) + " and " + geom_name(m, g2);
      }
    }
    if (pairs > 0) {
      out.push_back("contacts can act between " + first +
                    (pairs > 1 ? " (and " + std::to_string(pairs - 1) + " more pairs)" : ""));
    }
  }
  for (int j = 0; j < m->njnt; ++j) {
    const std::string joint = "joint " + std::to_string(j + 1);
    if (m->jnt_limited[j] && !(m->opt.disableflags & mjDSBL_LIMIT))
      out.push_back(joint + " has a range limit");
    if (m->dof_frictionloss[m->jnt_dofadr[j]] > 0 && !(m->opt.disableflags & mjDSBL_FRICTIONLOSS))
      out.push_back(joint + " has friction loss");
  }
  if (m->neq > 0 && !(m->opt.disableflags & mjDSBL_EQUALITY))
    out.push_back("it has " + std::to_string(m->neq) + " equality constraint(s)");
  return out;
}

void require_smooth(const mjModel* m, const std::string& what) {
  const std::vector<std::string> why = nonsmooth_constraints(m);
  if (why.empty()) return;
  throw std::invalid_argument(what + " needs a smooth model, and in this one " + why.front() +
                              " (the section map is then not differentiable; disable them: "
                              "contype/conaffinity 0, constraint=\"disable\" or no limit)");
}

Eigen::Vector3d toes_in_last_body(const mjModel* m) {
  const int last = m->nbody - 1;
  const int joint = m->body_jntadr[last];
  const Eigen::Vector3d anchor = Eigen::Map<const Eigen::Vector3d>(m->jnt_pos + 3 * joint);
  Eigen::Vector3d toes =
      anchor + 2 * (Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * last) - anchor);
  double farthest = -1;
  for (int g = 0; g < m->ngeom; ++g) {
    const int type = m->geom_type[g];
    if (m->geom_bodyid[g] != last ||
        (type != mjGEOM_CAPSULE && type != mjGEOM_CYLINDER && type != mjGEOM_BOX))
      continue;
    // the geom's long axis is its local z; a capsule's cap adds its radius
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> R;  // MuJoCo's matrices are row-major
    mju_quat2Mat(R.data(), m->geom_quat + 4 * g);
    const Eigen::Vector3d axis = R.col(2);
    const double half = m->geom_size[3 * g + (type == mjGEOM_BOX ? 2 : 1)] +
                        (type == mjGEOM_CAPSULE ? m->geom_size[3 * g] : 0.0);
    const Eigen::Vector3d centre = Eigen::Map<const Eigen::Vector3d>(m->geom_pos + 3 * g);
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d end = centre + side * half * axis;
      if ((end - anchor).norm() > farthest) {
        farthest = (end - anchor).norm();
        toes = end;
      }
    }
  }
  return toes;
}

Eigen::Vector3d toes_position(const mjModel* m, const mjData* d, const Eigen::Vector3d& toes) {
  const int last = m->nbody - 1;
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d->xmat + 9 * last);
  return Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * last) + R * toes;
}

}  // namespace gymsim
