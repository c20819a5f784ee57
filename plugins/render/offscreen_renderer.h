// Headless pictures of a chain with MuJoCo's own renderer: an OSMesa context
// (no window, no display), MuJoCo's scene and its off-screen buffer.
//
//   qpos => mj_kinematics => mjv_updateScene => mjr_render (+ overlay) => mjr_readPixels
//
// The camera is fixed and framed from the robot's reach: it looks along the hinge
// axis at the plane of motion, the axis pointing at the viewer (positive angles
// turn counter-clockwise on screen) and up against gravity, centred on the bar,
// with the whole circle the chain can sweep in view. The shipped models (axis
// world -y, gravity -z) are seen along +y, x to the right.
// What is drawn behind the chain is RenderSettings::scene (render/scene_decor.h): a plain white
// wall, or the gym; with `plain`, shadows, reflections, skybox, fog and haze are off. The gym
// scene frames the pivot a little above centre, so that the ground shows below the swing.
// The GL context is current on the thread that made the renderer: use it there only.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "plugins/base/command_doc.h"
#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/frame_pixels.h"
#include "plugins/render/scene_decor.h"

struct osmesa_context;  // <GL/osmesa.h>'s OSMesaContext points to one

namespace gymsim {

// The picture's frame in world coordinates, columns (right, forward, up):
// forward = -axis (into the picture), up = -g / |g| (+z without gravity), made
// perpendicular to the axis, right = forward x up = up x axis.
Eigen::Matrix3d view_frame(const Eigen::Vector3d& axis, const Eigen::Vector3d& gravity);

struct RenderSettings {
  int width = 1280;                    // [pixels], at most the model's offwidth (a video's even)
  int height = 720;                    // [pixels], at most offheight (a video's even)
  int samples = 4;                     // multisamples of the off-screen buffer (0: none)
  int slices = 28;                     // facets around capsules and spheres (MuJoCo's default)
  bool overlay = true;                 // draw the text block (time, revolutions, ...)
  bool plain = true;                   // no shadows, reflection, skybox, fog or haze
  SceneStyle scene = SceneStyle::gym;  // what is drawn behind the chain
  double margin = 1.2;                 // framed radius / reach (room for links and joints)

  // throws FieldError (`size`) for a size the model cannot render
  void validate(const mjModel* m) const;
};

// the arguments of a picture: size (width x height) and scene
std::vector<ArgumentDoc> picture_argument_docs();

// The OSMesa context, current on the constructing thread, drawing into its own
// RGBA buffer of the picture's size (MuJoCo renders into its off-screen FBO).
class OsMesaContext {
 public:
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;
  // binds the context to this thread (again, if another one was current)
  void make_current();

 private:
  int width_, height_;
  std::vector<unsigned char> buffer_;
  osmesa_context* ctx_ = nullptr;
};

// mjr_makeContext / mjr_freeContext (needs the GL context current).
class RenderContext {
 public:
  RenderContext(const mjModel* m, int fontscale);
  ~RenderContext() { mjr_freeContext(&con_); }
  RenderContext(const RenderContext&) = delete;
  RenderContext& operator=(const RenderContext&) = delete;
  mjrContext* get() { return &con_; }

 private:
  mjrContext con_;
};

// mjv_makeScene / mjv_freeScene.
class Scene {
 public:
  Scene(const mjModel* m, int maxgeom);
  ~Scene() { mjv_freeScene(&scn_); }
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  mjvScene* get() { return &scn_; }

 private:
  mjvScene scn_;
};

// What is drawn over the picture: two columns of text (names and values, '\n' between lines)
// in the top-left corner of `text_box` (empty: the picture's), and figures (not owned) in their
// rectangles (pixels from the bottom left).
struct Overlay {
  std::string names, values;
  std::string title;  // centred at the bottom, in the big font ("" for none)
  mjrRect text_box = {0, 0, 0, 0};
  std::vector<std::pair<mjrRect, mjvFigure*>> figures;
};

class OffscreenRenderer {
 public:
  // Copies the model (its visual settings are changed for the picture only).
  // Throws std::invalid_argument for a bad size, std::runtime_error if OSMesa
  // or the off-screen buffer cannot be had.
  OffscreenRenderer(const mjModel* model, const ChainInfo& chain, const RenderSettings& settings);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // Draws the chain at qpos, the trail (if given), the overlay's text (if enabled) and its
  // figures into the off-screen buffer.
  void draw(const Eigen::VectorXd& qpos, const Overlay& overlay = {}, const Trail* trail = nullptr);
  // where the toes (toes_in_last_body) are at qpos, world frame
  Eigen::Vector3d toes(const Eigen::VectorXd& qpos);
  Eigen::Vector3d toes_now() const;  // the toes at the current pose (pose())
  // Draws several poses into one picture (a multi-exposure stick diagram):
  // links thinned by `thin`, poses listed first drawn lightest.
  void draw_poses(const std::vector<Eigen::VectorXd>& poses, double thin = 0.5);
  // Reads the last drawing: width * height pixels laid out as `pixels` says, bottom row first
  // (OpenGL's order). RGBA is the buffer's own layout: without multisampling, a copy (ten times
  // faster than RGB, which the GL packs pixel by pixel). Checks that the GL reported no error.
  void read(unsigned char* out, FramePixels pixels = FramePixels::rgb);

  int width() const { return settings_.width; }
  int height() const { return settings_.height; }
  size_t frame_bytes(FramePixels pixels = FramePixels::rgb) const {
    return gymsim::frame_bytes(pixels, width(), height());
  }
  const RenderSettings& settings() const { return settings_; }

 private:
  void pose(const Eigen::VectorXd& qpos);
  void set_camera(const Eigen::Vector3d& pivot);
  void add_decor(const Trail* trail);
  void draw_title(const std::string& title);
  void render_scene(const Overlay* overlay);

  RenderSettings settings_;
  ModelPtr m_;  // own copy: visual settings for this picture
  DataPtr d_;
  OsMesaContext gl_;
  RenderContext con_;
  Scene scn_;
  mjvOption opt_;
  Eigen::Matrix3d view_;  // view_frame() of the chain
  mjvCamera cam_;         // free, or user when up is not +z (scn_'s GL cameras set once)
  mjrRect viewport_;
  double reach_;  // the chain's extent from the pivot: its reach, or its geoms' where further [m]
  SceneFrame frame_;              // where the decor goes
  Eigen::Vector3d toes_in_body_;  // toes_in_last_body
  bool stand_in_ = false;         // the chain has no geoms: add_stand_in_links draws it
};

}  // namespace gymsim
