// What gymsim adds to MuJoCo's scene of a chain, as decor geoms of its own (RenderSettings::
// scene): the plain white wall, or the gym (a backdrop, the ground as a horizon below the
// swing, the high bar's far upright and guy cables), and the trail of the toes.
//
// The camera looks along the hinge axis (view_frame): the ground is seen edge on, so it is a
// box whose face towards the camera fills the picture below the floor line; the near upright
// would hide the chain, so only the far one (behind the plane of motion) is drawn. A model
// that has a floor of its own (a plane geom) keeps it, and gets no gymsim ground.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <deque>
#include <vector>

namespace gymsim {

enum class SceneStyle {
  plain,  // a white wall behind the chain (the papers' figures)
  gym,    // backdrop, ground, the bar's frame
};
const char* to_string(SceneStyle s);
SceneStyle parse_scene_style(const std::string& name);  // throws FieldError (`scene`)

// Where the picture looks from, for placing the decor: the view frame (right, forward, up),
// the pivot, the chain's reach and the camera's distance and half field of view [rad].
struct SceneFrame {
  Eigen::Matrix3d view;
  Eigen::Vector3d pivot;
  double reach = 1, distance = 1, half_fovy = 0.4, aspect = 16.0 / 9.0;
  bool model_has_floor = false;
};

// the floor line below the pivot, in reaches: the lowest toe (one reach) and a little room
inline constexpr double kFloorDepth = 1.1;

// Adds the style's geoms to the scene (as many as it has room for).
void add_scene_decor(mjvScene* scn, SceneStyle style, const SceneFrame& frame);

// Links drawn for a model whose chain has no geoms of its own (a URDF without collision
// geometry): a capsule from each joint to the next, the last to the toes (`toes`, world), at
// the kinematics in d.
void add_stand_in_links(mjvScene* scn, const mjModel* m, const mjData* d,
                        const Eigen::Vector3d& toes, double radius);

// The toes' path over the last `seconds` of frames: points at the frame times they were
// drawn, the oldest first.
class Trail {
 public:
  explicit Trail(double seconds) : seconds_(seconds) {}
  void add(double t, const Eigen::Vector3d& toes);
  struct Point {
    double t;
    Eigen::Vector3d position;
  };
  const std::deque<Point>& points() const { return points_; }
  bool enabled() const { return seconds_ > 0; }

 private:
  double seconds_;
  std::deque<Point> points_;
};

// Adds the trail as line segments fading from `rgba` (the newest) to transparent (the oldest),
// `width` pixels wide.
void add_trail(mjvScene* scn, const Trail& trail, const float rgba[4], double width);

}  // namespace gymsim
