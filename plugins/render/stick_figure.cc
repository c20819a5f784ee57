#include "plugins/render/stick_figure.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "plugins/base/field_error.h"
#include "plugins/render/offscreen_renderer.h"

namespace gymsim {
namespace {

const Eigen::Vector3f kWhite(1, 1, 1);
const Eigen::Vector3f kJoint(0.15f, 0.15f, 0.15f);    // the models' joint spheres
const Eigen::Vector3f kBar(0.3f, 0.3f, 0.34f);        // the bar's section
const Eigen::Vector3f kUpright(0.72f, 0.72f, 0.75f);  // the upright under it

// sizes as fractions of the picture's shorter side, for the current pose
constexpr double kLinkWidth = 0.008, kJointRadius = 0.009, kBarRadius = 0.014;
constexpr double kUprightWidth = 0.006;
constexpr double kTrailThin = 0.6;   // a trail pose's widths relative to the current one's
constexpr double kTextCell = 0.005;  // a pixel of the time's font

Eigen::Vector3d vec3(const mjtNum* p) { return Eigen::Vector3d(p[0], p[1], p[2]); }

// a body's colour: its first geom that is not a sphere (a joint), else its first geom
Eigen::Vector3f body_colour(const mjModel* m, int body) {
  const int first = m->body_geomadr[body], count = m->body_geomnum[body];
  if (count <= 0) return kJoint;
  int g = first;
  for (int i = first; i < first + count; ++i) {
    if (m->geom_type[i] != mjGEOM_SPHERE) {
      g = i;
      break;
    }
  }
  const float* rgba =
      m->geom_matid[g] >= 0 ? m->mat_rgba + 4 * m->geom_matid[g] : m->geom_rgba + 4 * g;
  return Eigen::Vector3f(rgba[0], rgba[1], rgba[2]);
}

// The far end of the chain: of the last body's geoms, the end farthest from its joint (a capsule's
// or cylinder's end along its axis, another geom's centre); without geoms, the joint plus twice
// the body's centre-of-mass offset (as ChainInfo::reach counts it).
Eigen::Vector3d tip(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& joint) {
  Eigen::Vector3d best = joint;
  const int first = m->body_geomadr[body], count = m->body_geomnum[body];
  for (int g = first; g < first + count; ++g) {
    const Eigen::Vector3d centre = vec3(d->geom_xpos + 3 * g);
    const mjtNum* R = d->geom_xmat + 9 * g;
    const Eigen::Vector3d along(R[2], R[5], R[8]);  // the geom's z axis
    const bool long_geom = m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_CYLINDER;
    const double half = long_geom ? m->geom_size[3 * g + 1] : 0;
    for (const Eigen::Vector3d& end :
         {Eigen::Vector3d(centre + half * along), Eigen::Vector3d(centre - half * along)}) {
      if ((end - joint).norm() > (best - joint).norm()) best = end;
    }
  }
  if ((best - joint).norm() > 1e-9) return best;
  return joint + 2 * (vec3(d->xipos + 3 * body) - joint);
}

// the width, once the size is checked (before the canvas is made)
int checked_width(int width, int height) {
  validate_stick_size(width, height);
  return width;
}

}  // namespace

void validate_stick_size(int width, int height) {
  if (width < 16 || width > 7680 || height < 16 || height > 4320) {
    throw FieldError("size", std::to_string(width) + "x" + std::to_string(height) +
                                 ": a stick picture is 16..7680 x 16..4320 pixels");
  }
}

std::vector<double> StickTrail::times(double t) const {
  std::vector<double> out;
  if (instants <= 0 || stride <= 0 || fps <= 0) return out;
  const long k = std::lround(t * fps);
  const bool on_clock = static_cast<double>(k) / fps == t;
  for (int j = instants; j >= 1; --j) {
    const long back = static_cast<long>(j) * stride;
    const double at =
        on_clock ? static_cast<double>(k - back) / fps : t - static_cast<double>(back) / fps;
    if (at >= 0) out.push_back(at);
  }
  return out;
}

StickFigure::StickFigure(const mjModel* m, const ChainInfo& chain, const RenderSettings& picture,
                         const StickTrail& trail)
    : m_(m),
      d_(make_data(m)),
      trail_(trail),
      clock_(picture.overlay),
      view_(view_frame(chain.axis, vec3(m->opt.gravity))),
      canvas_(checked_width(picture.width, picture.height), picture.height) {
  if (!(picture.margin >= 1)) throw FieldError("margin", "must be at least 1");
  // the pivot as the renderer has it: joint 1's anchor at the reference pose
  mj_kinematics(m_, d_.get());
  pivot_ = vec3(d_->xanchor);
  // the circle of radius margin * reach fills the shorter side, as the renderer frames it
  scale_ = std::min(width(), height()) / (2 * picture.margin * std::max(chain.reach, 1e-3));
  for (int b = 1; b <= chain.n; ++b) colour_.push_back(body_colour(m, b));
}

Eigen::Vector2d StickFigure::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d r = world - pivot_;
  return Eigen::Vector2d(0.5 * width() + scale_ * r.dot(view_.col(0)),
                         0.5 * height() + scale_ * r.dot(view_.col(2)));
}

std::vector<Eigen::Vector2d> StickFigure::points(const Eigen::VectorXd& qpos) {
  if (qpos.size() != m_->nq) throw std::invalid_argument("StickFigure: qpos has the wrong size");
  Eigen::Map<Eigen::VectorXd>(d_->qpos, m_->nq) = qpos;
  mj_kinematics(m_, d_.get());
  const int n = m_->njnt;
  Points p;
  for (int j = 0; j < n; ++j) p.push_back(project(vec3(d_->xanchor + 3 * j)));
  p.push_back(project(tip(m_, d_.get(), n, vec3(d_->xanchor + 3 * (n - 1)))));
  return p;
}

void StickFigure::remember(double t, const Eigen::VectorXd& qpos) {
  if (trail_.instants <= 0) return;
  // what no later picture shows: older than the trail's span (and half a frame)
  const double span = (trail_.instants * trail_.stride + 0.5) / trail_.fps;
  kept_.erase(kept_.begin(), kept_.lower_bound(t - span));
  kept_[t] = points(qpos);
}

void StickFigure::draw_pose(const Points& p, bool current, float fade) {
  const double side = std::min(width(), height());
  const double thin = current ? 1.0 : kTrailThin;
  const double link = std::max(1.0, kLinkWidth * side) * thin;
  const double joint = std::max(1.5, kJointRadius * side) * thin;
  auto faded = [fade](const Eigen::Vector3f& c) -> Eigen::Vector3f {
    return c + fade * (kWhite - c);
  };
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    canvas_.line(p[i], p[i + 1], link, faded(colour_[std::min(i, colour_.size() - 1)]));
  }
  for (size_t i = 1; i + 1 < p.size(); ++i) canvas_.disc(p[i], joint, faded(kJoint));
}

void StickFigure::draw(double t, const Eigen::VectorXd& qpos) {
  canvas_.clear(kWhite);
  const double side = std::min(width(), height());
  const Eigen::Vector2d centre = project(pivot_);
  canvas_.line(centre, Eigen::Vector2d(centre.x(), -side), kUprightWidth * side, kUpright);
  const std::vector<double> times = trail_.times(t);
  const int n = static_cast<int>(times.size());
  for (int i = 0; i < n; ++i) {
    const auto kept = kept_.find(times[i]);
    if (kept == kept_.end()) continue;
    // the newest earlier pose 0.3 of the way to white, the oldest 0.85
    const int age = n - i;  // 1 for the newest
    const float fade = 0.3f + 0.55f * static_cast<float>(age - 1) /
                                  static_cast<float>(std::max(1, trail_.instants - 1));
    draw_pose(kept->second, false, fade);
  }
  draw_pose(points(qpos), true, 0);
  canvas_.disc(centre, std::max(2.0, kBarRadius * side), kBar);
  canvas_.disc(centre, std::max(0.5, 0.4 * kBarRadius * side), kWhite);
  if (!clock_) return;
  // the time, top left
  const double cell = std::max(1.0, std::round(kTextCell * side));  // crisp: whole pixels
  canvas_.text(fmt::format("t = {:.3f} s", t), Eigen::Vector2d(4 * cell, height() - 4 * cell), cell,
               kJoint);
}

void StickFigure::read(unsigned char* rgb) const {
  std::copy(canvas_.rgb().begin(), canvas_.rgb().end(), rgb);
}

}  // namespace gymsim
