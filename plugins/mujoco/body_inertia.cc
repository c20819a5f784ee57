#include "plugins/mujoco/body_inertia.h"

#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {
namespace {

bool equal(const mjtNum* a, const mjtNum* b, int n) {
  for (int i = 0; i < n; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

// the compiler's test of a frame that coincides with its body's: exactly zero, exactly identity
bool null_pose(const mjtNum* pos, const mjtNum* quat) {
  const mjtNum zero[3] = {0, 0, 0}, identity[4] = {1, 0, 0, 0};
  return equal(pos, zero, 3) && equal(quat, identity, 4);
}

// geom_ or site_sameframe: 1 the body frame, 2 the body's inertial frame, 0 neither
mjtByte sameframe(const mjModel* m, int body, const mjtNum* pos, const mjtNum* quat) {
  if (null_pose(pos, quat)) return 1;
  return equal(pos, m->body_ipos + 3 * body, 3) && equal(quat, m->body_iquat + 4 * body, 4) ? 2 : 0;
}

void write(mjModel* m, int b, const BodyInertia& v) {
  m->body_mass[b] = v.mass;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * b + k] = v.com[k];
    m->body_inertia[3 * b + k] = v.inertia[k];
  }
  m->body_sameframe[b] = null_pose(m->body_ipos + 3 * b, m->body_iquat + 4 * b);
  for (int g = m->body_geomadr[b]; g < m->body_geomadr[b] + m->body_geomnum[b]; ++g)
    m->geom_sameframe[g] = sameframe(m, b, m->geom_pos + 3 * g, m->geom_quat + 4 * g);
  for (int s = 0; s < m->nsite; ++s) {
    if (m->site_bodyid[s] == b)
      m->site_sameframe[s] = sameframe(m, b, m->site_pos + 3 * s, m->site_quat + 4 * s);
  }
}

// `loaded`'s value of each statistic mj_setConst did not give (`derived`): the file's own
void keep_given(mjStatistic& stat, const mjStatistic& loaded, const mjStatistic& derived) {
  if (loaded.meaninertia != derived.meaninertia) stat.meaninertia = loaded.meaninertia;
  if (loaded.meanmass != derived.meanmass) stat.meanmass = loaded.meanmass;
  if (loaded.meansize != derived.meansize) stat.meansize = loaded.meansize;
  if (loaded.extent != derived.extent) stat.extent = loaded.extent;
  if (!equal(loaded.center, derived.center, 3)) {
    for (int k = 0; k < 3; ++k) stat.center[k] = loaded.center[k];
  }
}

}  // namespace

BodyInertia body_inertia(const mjModel* m, int body) {
  BodyInertia v;
  v.mass = m->body_mass[body];
  v.com = Eigen::Map<const Eigen::Vector3d>(m->body_ipos + 3 * body);
  v.inertia = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * body);
  return v;
}

void set_body_inertias(mjModel* m, const std::map<int, BodyInertia>& bodies) {
  if (bodies.empty()) return;
  DataPtr d = make_data(m);
  const mjStatistic loaded = m->stat;
  mj_setConst(m, d.get());  // on the numbers as loaded: what differs from `loaded` was given
  const mjStatistic derived = m->stat;
  for (const auto& [b, v] : bodies) write(m, b, v);
  mj_setConst(m, d.get());
  keep_given(m->stat, loaded, derived);
}

}  // namespace gymsim
