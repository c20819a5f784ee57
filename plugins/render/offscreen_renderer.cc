#include "plugins/render/offscreen_renderer.h"

#include <GL/osmesa.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "plugins/base/field_error.h"

namespace gymsim {
namespace {

constexpr int kMaxPoses = 64;         // poses one stick diagram may hold
constexpr int kMaxDecor = 1024;       // the scene's decor and the trail's segments
constexpr double kCentreDrop = 0.12;  // the gym scene's view centre below the pivot, in reaches

// the model copy the picture is drawn from: visual settings only, dynamics untouched
ModelPtr picture_model(const mjModel* model, const RenderSettings& s) {
  s.validate(model);
  ModelPtr m = copy_model(model);
  // the off-screen buffer is made the picture's size (no bigger than the model allows)
  m->vis.global.offwidth = s.width;
  m->vis.global.offheight = s.height;
  m->vis.quality.offsamples = s.samples;
  m->vis.quality.numslices = s.slices;
  m->vis.quality.numstacks = std::max(4, s.slices * 16 / 28);
  if (s.plain) m->vis.quality.shadowsize = 0;
  // a model without a light (a URDF, a hand-written file) would be lit by MuJoCo's dim
  // headlight alone: light it about as the shipped models' key light does
  if (m->nlight == 0) {
    m->vis.headlight.active = 1;
    for (int i = 0; i < 3; ++i) {
      m->vis.headlight.ambient[i] = 0.35f;
      m->vis.headlight.diffuse[i] = 0.7f;
      m->vis.headlight.specular[i] = 0.3f;
    }
  }
  return m;
}

// MuJoCo's font scale for a picture height: 150 % at 720 rows, in steps of 50
int font_scale(int height) {
  const int scale = 50 * static_cast<int>(std::lround(height / 720.0 * 3.0));
  return std::clamp(scale, 50, 300);
}

}  // namespace

Eigen::Matrix3d view_frame(const Eigen::Vector3d& axis, const Eigen::Vector3d& gravity) {
  const Eigen::Vector3d forward = -axis.normalized();
  Eigen::Vector3d up =
      gravity.norm() > 0 ? Eigen::Vector3d(-gravity.normalized()) : Eigen::Vector3d::UnitZ();
  up -= up.dot(forward) * forward;  // nothing to remove when the axis is horizontal
  if (up.norm() < 1e-6) up = Eigen::Vector3d::UnitY();  // a vertical axis without gravity
  up.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = forward.cross(up);
  frame.col(1) = forward;
  frame.col(2) = up;
  return frame;
}

void RenderSettings::validate(const mjModel* m) const {
  // a PNG may have any size; a video's must also be even (RecordSettings::validate)
  if (width <= 0 || height <= 0) {
    throw FieldError("size", std::to_string(width) + "x" + std::to_string(height) +
                                 ": width and height must be positive");
  }
  if (width > m->vis.global.offwidth || height > m->vis.global.offheight) {
    throw FieldError("size", std::to_string(width) + "x" + std::to_string(height) +
                                 " is larger than the model's off-screen buffer " +
                                 std::to_string(m->vis.global.offwidth) + "x" +
                                 std::to_string(m->vis.global.offheight) +
                                 " (<visual><global offwidth/offheight>)");
  }
  if (samples < 0 || samples > 16) throw FieldError("samples", "must be in [0, 16]");
  if (slices < 4 || slices > 100) throw FieldError("slices", "must be in [4, 100]");
  if (!(margin >= 1)) throw FieldError("margin", "must be at least 1");
}

OsMesaContext::OsMesaContext(int width, int height)
    : width_(width), height_(height), buffer_(static_cast<size_t>(4) * width * height) {
  ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (!ctx_) throw std::runtime_error("cannot create an OSMesa context (OSMesaCreateContextExt)");
  make_current();
}

OsMesaContext::~OsMesaContext() { OSMesaDestroyContext(ctx_); }

void OsMesaContext::make_current() {
  if (OSMesaGetCurrentContext() == ctx_) return;
  if (!OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
    throw std::runtime_error("cannot make the OSMesa context current (OSMesaMakeCurrent)");
  }
}

RenderContext::RenderContext(const mjModel* m, int fontscale) {
  mjr_defaultContext(&con_);
  mjr_makeContext(m, &con_, fontscale);  // failures go to MuJoCo's error handler
}

Scene::Scene(const mjModel* m, int maxgeom) {
  mjv_defaultScene(&scn_);
  mjv_makeScene(m, &scn_, maxgeom);
}

OffscreenRenderer::OffscreenRenderer(const mjModel* model, const ChainInfo& chain,
                                     const RenderSettings& settings)
    : settings_(settings),
      m_(picture_model(model, settings)),
      d_(make_data(m_.get())),
      gl_(settings.width, settings.height),
      con_(m_.get(), font_scale(settings.height)),
      scn_(m_.get(), m_->ngeom * kMaxPoses + kMaxDecor),
      viewport_{0, 0, settings.width, settings.height},
      reach_(chain.reach),
      toes_in_body_(toes_in_last_body(m_.get())) {
  mjrContext* con = con_.get();
  mjr_setBuffer(mjFB_OFFSCREEN, con);
  if (con->currentBuffer != mjFB_OFFSCREEN) {
    throw std::runtime_error("the off-screen buffer is not available (mjr_setBuffer)");
  }
  if (con->offWidth < settings.width || con->offHeight < settings.height) {
    throw std::runtime_error("the off-screen buffer is " + std::to_string(con->offWidth) + "x" +
                             std::to_string(con->offHeight) + ", smaller than the picture");
  }

  mjv_defaultOption(&opt_);
  mjvScene* scn = scn_.get();
  if (settings.plain) {
    scn->flags[mjRND_SHADOW] = 0;
    scn->flags[mjRND_REFLECTION] = 0;
    scn->flags[mjRND_SKYBOX] = 0;
    scn->flags[mjRND_FOG] = 0;
    scn->flags[mjRND_HAZE] = 0;
  }

  // looking along the hinge axis at the pivot: joint 1's anchor at the reference pose
  const mjtNum* gravity = m_->opt.gravity;
  view_ = view_frame(chain.axis, Eigen::Vector3d(gravity[0], gravity[1], gravity[2]));
  mj_kinematics(m_.get(), d_.get());
  const Eigen::Vector3d pivot(d_->xanchor[0], d_->xanchor[1], d_->xanchor[2]);
  // what the picture frames: the chain's geoms, each to its bounding sphere, at the reference
  // pose (straight for the shipped chains), not only the reach to the last centre of mass's
  // mirror (a gymnast's feet are beyond it)
  stand_in_ = true;  // no geom on the chain: links drawn in its place
  for (int g = 0; g < m_->ngeom; ++g) {
    if (m_->geom_bodyid[g] == 0) continue;  // the bar, the floor: not the chain
    stand_in_ = false;
    const Eigen::Vector3d at(d_->geom_xpos[3 * g], d_->geom_xpos[3 * g + 1],
                             d_->geom_xpos[3 * g + 2]);
    reach_ = std::max(reach_, (at - pivot).norm() + m_->geom_rbound[g]);
  }
  set_camera(pivot);
  frame_.view = view_;
  frame_.pivot = pivot;
  frame_.reach = std::max(reach_, 1e-3);
  frame_.distance = cam_.distance;
  frame_.half_fovy = 0.5 * m_->vis.global.fovy * M_PI / 180;
  frame_.aspect = static_cast<double>(width()) / height();
  for (int i = 0; i < m_->ngeom; ++i) frame_.model_has_floor |= m_->geom_type[i] == mjGEOM_PLANE;
}

// The free camera when up is world +z: azimuth from the view direction, level.
// Otherwise (the free camera cannot roll) user GL cameras built from view_, with
// the free camera's frustum and eye separation; mjv_updateCamera leaves those alone.
void OffscreenRenderer::set_camera(const Eigen::Vector3d& pivot) {
  mjv_defaultCamera(&cam_);
  // the gym's ground shows below the swing: the view's centre a little below the pivot, the
  // top of the swing (one reach up) still in view
  const Eigen::Vector3d centre = settings_.scene == SceneStyle::gym
                                     ? Eigen::Vector3d(pivot - kCentreDrop * reach_ * view_.col(2))
                                     : pivot;
  for (int i = 0; i < 3; ++i) cam_.lookat[i] = centre[i];
  // the circle of radius margin * reach around the pivot fits the narrower field of view
  const double half_fovy = 0.5 * m_->vis.global.fovy * M_PI / 180;
  const double aspect = static_cast<double>(width()) / height();
  const double half_fovx = std::atan(std::tan(half_fovy) * aspect);
  const double radius = settings_.margin * std::max(reach_, 1e-3);
  cam_.distance = radius / std::tan(std::min(half_fovy, half_fovx));

  const Eigen::Vector3d right = view_.col(0), forward = view_.col(1), up = view_.col(2);
  if ((up - Eigen::Vector3d::UnitZ()).norm() < 1e-9) {
    cam_.type = mjCAMERA_FREE;
    cam_.azimuth = std::atan2(forward.y(), forward.x()) * 180 / M_PI;
    cam_.elevation = 0;
    return;
  }
  cam_.type = mjCAMERA_USER;
  mjvScene* scn = scn_.get();
  const double znear = m_->vis.map.znear * m_->stat.extent;
  for (int view = 0; view < 2; ++view) {
    const double side = (view ? 0.5 : -0.5) * m_->vis.global.ipd;
    const Eigen::Vector3d eye = centre - cam_.distance * forward + side * right;
    mjvGLCamera& c = scn->camera[view];
    for (int i = 0; i < 3; ++i) {
      c.pos[i] = static_cast<float>(eye[i]);
      c.forward[i] = static_cast<float>(forward[i]);
      c.up[i] = static_cast<float>(up[i]);
    }
    c.frustum_center = 0;
    c.frustum_top = static_cast<float>(znear * std::tan(half_fovy));
    c.frustum_bottom = -c.frustum_top;
    c.frustum_near = static_cast<float>(znear);
    c.frustum_far = static_cast<float>(m_->vis.map.zfar * m_->stat.extent);
  }
  scn->enabletransform = 0;
}

OffscreenRenderer::~OffscreenRenderer() {
  // mjr_freeContext (in con_'s destructor) frees GL objects of this context
  try {
    gl_.make_current();
  } catch (...) {
  }
}

void OffscreenRenderer::pose(const Eigen::VectorXd& qpos) {
  if (qpos.size() != m_->nq) throw std::invalid_argument("pose: qpos has the wrong size");
  Eigen::Map<Eigen::VectorXd>(d_->qpos, m_->nq) = qpos;
  mj_kinematics(m_.get(), d_.get());
  mj_camlight(m_.get(), d_.get());
}

void OffscreenRenderer::add_decor(const Trail* trail) {
  mjvScene* scn = scn_.get();
  add_scene_decor(scn, settings_.scene, frame_);
  if (stand_in_) add_stand_in_links(scn, m_.get(), d_.get(), toes_now(), 0.02 * frame_.reach);
  if (trail) {
    const float red[4] = {0.86f, 0.13f, 0.33f, 0.95f};
    add_trail(scn, *trail, red, std::max(2.0, height() / 240.0));
  }
}

// centred at the bottom, over the ground, in the big font (MuJoCo 2.2's overlay grid has no
// centre)
void OffscreenRenderer::draw_title(const std::string& title) {
  mjrContext* con = con_.get();
  int width = 0;
  for (const char c : title) width += con->charWidthBig[static_cast<unsigned char>(c) & 127];
  const float x =
      0.5f * static_cast<float>(this->width() - width) / static_cast<float>(this->width());
  const float y = 0.6f * static_cast<float>(con->charHeightBig) / static_cast<float>(height());
  mjr_text(mjFONT_BIG, title.c_str(), con, x, y, 1, 1, 1);
}

void OffscreenRenderer::render_scene(const Overlay* overlay) {
  mjrContext* con = con_.get();
  mjr_render(viewport_, scn_.get(), con);
  if (!overlay) return;
  if (!overlay->title.empty()) draw_title(overlay->title);
  if (settings_.overlay && !overlay->names.empty()) {
    const mjrRect box = overlay->text_box.width > 0 ? overlay->text_box : viewport_;
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, box, overlay->names.c_str(),
                overlay->values.empty() ? nullptr : overlay->values.c_str(), con);
  }
  for (const auto& [rect, figure] : overlay->figures) mjr_figure(rect, figure, con);
}

void OffscreenRenderer::draw(const Eigen::VectorXd& qpos, const Overlay& overlay,
                             const Trail* trail) {
  gl_.make_current();
  pose(qpos);
  mjv_updateScene(m_.get(), d_.get(), &opt_, nullptr, &cam_, mjCAT_ALL, scn_.get());
  add_decor(trail);
  render_scene(&overlay);
}

Eigen::Vector3d OffscreenRenderer::toes(const Eigen::VectorXd& qpos) {
  pose(qpos);
  return toes_now();
}

Eigen::Vector3d OffscreenRenderer::toes_now() const {
  return toes_position(m_.get(), d_.get(), toes_in_body_);
}

void OffscreenRenderer::draw_poses(const std::vector<Eigen::VectorXd>& poses, double thin) {
  if (poses.empty()) throw std::invalid_argument("draw_poses: no poses");
  if (static_cast<int>(poses.size()) > kMaxPoses) {
    throw std::invalid_argument("a stick diagram holds at most " + std::to_string(kMaxPoses) +
                                " poses");
  }
  gl_.make_current();
  mjvScene* scn = scn_.get();
  const int n = static_cast<int>(poses.size());
  for (int i = 0; i < n; ++i) {
    pose(poses[i]);
    const int first = scn->ngeom;
    if (i == 0) {
      mjv_updateScene(m_.get(), d_.get(), &opt_, nullptr, &cam_, mjCAT_ALL, scn);
    } else {
      mjv_addGeoms(m_.get(), d_.get(), &opt_, nullptr, mjCAT_DYNAMIC, scn);
    }
    if (stand_in_) add_stand_in_links(scn, m_.get(), d_.get(), toes_now(), 0.01 * frame_.reach);
    // thin links and joints; the earliest poses fade towards the background
    const float fade =
        0.55f * static_cast<float>(n - 1 - i) / static_cast<float>(std::max(1, n - 1));
    for (int g = i == 0 ? 0 : first; g < scn->ngeom; ++g) {
      mjvGeom& geom = scn->geoms[g];
      if (geom.category != mjCAT_DYNAMIC) continue;
      geom.size[0] *= static_cast<float>(thin);
      if (geom.type == mjGEOM_SPHERE) geom.size[1] = geom.size[2] = geom.size[0];
      if (geom.type == mjGEOM_CAPSULE) geom.size[1] = geom.size[0];
      for (int c = 0; c < 3; ++c) geom.rgba[c] += fade * (1 - geom.rgba[c]);
    }
  }
  render_scene(nullptr);
}

void OffscreenRenderer::read(unsigned char* out, FramePixels pixels) {
  gl_.make_current();
  if (pixels == FramePixels::rgb) {
    mjr_readPixels(out, nullptr, viewport_, con_.get());
  } else if (settings_.samples == 0) {
    // the off-screen buffer (bound by mjr_setBuffer) is RGBA: read as it is
    glReadPixels(viewport_.left, viewport_.bottom, viewport_.width, viewport_.height, GL_RGBA,
                 GL_UNSIGNED_BYTE, out);
  } else {
    // multisampled: mjr_readPixels resolves it, as RGB; spread into RGBA from the back
    mjr_readPixels(out, nullptr, viewport_, con_.get());
    for (size_t i = static_cast<size_t>(width()) * height(); i-- > 0;) {
      out[4 * i + 3] = 255;
      for (int c = 2; c >= 0; --c) out[4 * i + c] = out[3 * i + c];
    }
  }
  if (const int error = mjr_getError()) {
    throw std::runtime_error("OpenGL error " + std::to_string(error) + " while rendering");
  }
}

std::vector<ArgumentDoc> picture_argument_docs() {
  return {{"size",
           "the picture's width x height [pixels], at most the model's offwidth x "
           "offheight (even for a video; a stick figure: any size in 16..7680 x "
           "16..4320)"},
          {"scene",
           "behind the chain: gym (a backdrop, the ground, the bar's frame; a model's own "
           "floor is kept) or plain (a white wall)"}};
}

}  // namespace gymsim
