#include "plugins/render/scene_decor.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

// a decor geom of the scene, lit by MuJoCo's lights unless `emission` makes it glow
mjvGeom* add_geom(mjvScene* scn, int type, const Eigen::Vector3d& size, const Eigen::Vector3d& pos,
                  const Eigen::Matrix3d& frame, const float rgba[4], float emission) {
  if (scn->ngeom >= scn->maxgeom) return nullptr;
  mjtNum s[3], p[3], mat[9];
  for (int i = 0; i < 3; ++i) {
    s[i] = size[i];
    p[i] = pos[i];
    for (int j = 0; j < 3; ++j) mat[3 * i + j] = frame(i, j);
  }
  mjvGeom* g = scn->geoms + scn->ngeom++;
  mjv_initGeom(g, type, s, p, mat, rgba);
  g->category = mjCAT_DECOR;
  g->emission = emission;
  g->specular = 0;
  g->shininess = 0;
  return g;
}

// a capsule from a to b, `radius` thick
void add_segment(mjvScene* scn, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                 const float rgba[4], float emission) {
  mjvGeom* g = add_geom(scn, mjGEOM_CAPSULE, Eigen::Vector3d::Constant(radius), a,
                        Eigen::Matrix3d::Identity(), rgba, emission);
  if (g) mjv_makeConnector(g, mjGEOM_CAPSULE, radius, a[0], a[1], a[2], b[0], b[1], b[2]);
}

// how far behind the plane of motion the ground ends, in reaches
constexpr double kGroundBehind = 0.45;

// a wall facing the camera, `behind` the pivot, filling the view
void add_wall(mjvScene* scn, const SceneFrame& f, double behind, const float rgba[4],
              float emission) {
  const double depth = f.distance + behind;
  const double half = 2 * depth * std::tan(f.half_fovy) * std::max(1.0, f.aspect);
  add_geom(scn, mjGEOM_BOX, {half, 0.01, half}, f.pivot + behind * f.view.col(1), f.view, rgba,
           emission);
}

void add_gym(mjvScene* scn, const SceneFrame& f) {
  const Eigen::Vector3d forward = f.view.col(1), up = f.view.col(2), right = f.view.col(0);
  const double r = f.reach, behind = 2 * r;
  const float backdrop[4] = {0.56f, 0.64f, 0.75f, 1}, ground[4] = {0.50f, 0.47f, 0.44f, 1},
              steel[4] = {0.50f, 0.52f, 0.56f, 1};
  add_wall(scn, f, behind, backdrop, 0.25f);
  const Eigen::Vector3d floor = f.pivot - kFloorDepth * r * up;
  if (!f.model_has_floor) {
    // the ground from just before the chain to the backdrop, its top at the floor line
    const double half_width = 2 * (f.distance + behind) * std::tan(f.half_fovy) * f.aspect;
    const double half_depth = 0.5 * (behind + 0.5 * f.distance);
    const Eigen::Vector3d centre = floor + (behind - half_depth) * forward - 10 * r * up;
    add_geom(scn, mjGEOM_BOX, {half_width, half_depth, 10 * r}, centre, f.view, ground, 0.35f);
  }
  // the bar's far upright, and its two guy cables to the floor, behind the plane of motion
  const Eigen::Vector3d far = f.pivot + 0.35 * r * forward;
  add_segment(scn, far + 0.05 * r * up, floor + 0.35 * r * forward, 0.03 * r, steel, 0.2f);
  for (const double side : {-1.0, 1.0}) {
    add_segment(scn, far, floor + 0.35 * r * forward + side * 1.4 * r * right, 0.006 * r, steel,
                0.2f);
  }
}

}  // namespace

const char* to_string(SceneStyle s) { return s == SceneStyle::plain ? "plain" : "gym"; }

SceneStyle parse_scene_style(const std::string& name) {
  if (name == "plain") return SceneStyle::plain;
  if (name == "gym") return SceneStyle::gym;
  throw FieldError("scene", "'" + name + "': expected gym or plain");
}

void add_scene_decor(mjvScene* scn, SceneStyle style, const SceneFrame& frame) {
  if (style == SceneStyle::gym) {
    add_gym(scn, frame);
  } else {
    const float white[4] = {1, 1, 1, 1};
    add_wall(scn, frame, 4 * frame.reach + 1, white, 1);
  }
}

void Trail::add(double t, const Eigen::Vector3d& toes) {
  if (!enabled()) return;
  points_.push_back({t, toes});
  while (!points_.empty() && points_.front().t < t - seconds_) points_.pop_front();
}

void add_stand_in_links(mjvScene* scn, const mjModel* m, const mjData* d,
                        const Eigen::Vector3d& toes, double radius) {
  const float grey[4] = {0.45f, 0.47f, 0.5f, 1};
  for (int j = 0; j < m->njnt; ++j) {
    const Eigen::Vector3d a(d->xanchor[3 * j], d->xanchor[3 * j + 1], d->xanchor[3 * j + 2]);
    const Eigen::Vector3d b =
        j + 1 < m->njnt
            ? Eigen::Vector3d(d->xanchor[3 * j + 3], d->xanchor[3 * j + 4], d->xanchor[3 * j + 5])
            : toes;
    add_segment(scn, a, b, radius, grey, 0.1f);
  }
}

void add_trail(mjvScene* scn, const Trail& trail, const float rgba[4], double width) {
  const auto& p = trail.points();
  const size_t n = p.size();
  // as many of the newest segments as the scene has room for (a long trail at a high frame
  // rate has more than that: the oldest go)
  const size_t room = static_cast<size_t>(std::max(0, scn->maxgeom - scn->ngeom));
  for (size_t i = std::max<size_t>(1, n > room ? n - room : 1); i < n; ++i) {
    const float age = static_cast<float>(i) / static_cast<float>(n - 1);  // 1: the newest
    const float c[4] = {rgba[0], rgba[1], rgba[2], rgba[3] * age};
    // a GL line (a capsule per segment costs llvmpipe as much as the rest of the frame)
    mjvGeom* g = add_geom(scn, mjGEOM_LINE, Eigen::Vector3d::Constant(width), p[i - 1].position,
                          Eigen::Matrix3d::Identity(), c, 1);
    const Eigen::Vector3d &a = p[i - 1].position, &b = p[i].position;
    if (g) mjv_makeConnector(g, mjGEOM_LINE, width, a[0], a[1], a[2], b[0], b[1], b[2]);
  }
}

}  // namespace gymsim
