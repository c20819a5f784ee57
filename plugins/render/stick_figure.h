// The 2-D stick figure of a chain for a video (paper 1, Fig. 5c, 6c, 8c as a moving picture):
// links as lines, joints as dots, the bar as a dot on its upright, and the poses at earlier
// instants of the frame clock fading behind the current one. Drawn by StickCanvas, not OpenGL,
// so any size works.
//
// The projection is the 3-D renderer's (offscreen_renderer.h): looking along the hinge axis
// with up against gravity (view_frame), the pivot at the centre, the circle of radius
// margin * reach just in view. The points are MuJoCo's forward kinematics of the pose
// (mj_kinematics: the joints' anchors; the tip is the far end of the last body's geoms).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <map>
#include <vector>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/offscreen_renderer.h"
#include "plugins/render/stick_canvas.h"

namespace gymsim {

// Throws FieldError (`size`) unless width x height is within 16..7680 x 16..4320.
void validate_stick_size(int width, int height);

// The earlier instants a picture shows: `instants` poses, `stride` frames of the clock apart.
struct StickTrail {
  int instants = 8;  // earlier poses behind the current one (0: none)
  int stride = 3;    // frames between them
  int fps = 60;      // the frame clock: frame k at k / fps

  // The trail's times of the picture at t, oldest first: t - j stride / fps for j = instants..1,
  // those at or after 0. For t on the clock (t = k / fps) they are (k - j stride) / fps, the
  // values frame_times gives those frames.
  std::vector<double> times(double t) const;
};

class StickFigure {
 public:
  // The picture's width, height, margin and overlay (the time) from `picture`; the model must
  // outlive the figure. Throws FieldError (`size`, `margin`) for a picture out of range.
  StickFigure(const mjModel* m, const ChainInfo& chain, const RenderSettings& picture,
              const StickTrail& trail);

  // A world point in pixels: x to the right, y up from the picture's bottom-left corner.
  Eigen::Vector2d project(const Eigen::Vector3d& world) const;
  // The chain at qpos in pixels: the pivot, joints 2..n, the tip.
  std::vector<Eigen::Vector2d> points(const Eigen::VectorXd& qpos);

  // Keeps the pose at t for the trails of the pictures at t and later (times ascending).
  void remember(double t, const Eigen::VectorXd& qpos);
  // The picture at t: the upright, the poses remembered at the trail's times (the oldest
  // palest; missing ones left out), the pose qpos, the bar, the time (top left, with the overlay).
  void draw(double t, const Eigen::VectorXd& qpos);

  const StickCanvas& canvas() const { return canvas_; }
  int width() const { return canvas_.width(); }
  int height() const { return canvas_.height(); }
  size_t frame_bytes() const { return canvas_.rgb().size(); }
  // the last picture: width * height * 3 bytes of RGB, bottom row first
  void read(unsigned char* rgb) const;

 private:
  using Points = std::vector<Eigen::Vector2d>;
  // fade 0: the current pose at full width and colour; towards 1: thinner and paler
  void draw_pose(const Points& p, bool current, float fade);

  const mjModel* m_;
  DataPtr d_;
  StickTrail trail_;
  bool clock_;            // the time drawn
  Eigen::Matrix3d view_;  // view_frame() of the chain
  Eigen::Vector3d pivot_;
  double scale_;                         // pixels per metre
  std::vector<Eigen::Vector3f> colour_;  // per link
  std::map<double, Points> kept_;        // remembered poses by time
  StickCanvas canvas_;
};

}  // namespace gymsim
