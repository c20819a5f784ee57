// Pictures of a chain whose hinges turn about another horizontal axis: the
// camera looks along the model's own axis with up against gravity, so the
// acrobot turned in space (its axis along x, gravity along -y, a rotated first
// body) is drawn as the shipped one is, not edge-on.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "plugins/mujoco/chain.h"
#include "plugins/mujoco/mujoco_handles.h"
#include "plugins/render/offscreen_renderer.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

using testing::model_path;
using testing::slurp;
using testing::vec;

// The MJCF with every position and direction (pos, dir, axis, fromto, gravity)
// turned by R. The acrobot's bodies carry no orientation, so this turns the whole model.
std::string rotated(const std::string& xml, const Eigen::Matrix3d& R) {
  static const std::regex vector_attribute(R"re(\b(pos|dir|axis|fromto|gravity)="([^"]*)")re");
  std::string out;
  auto last = xml.cbegin();
  for (std::sregex_iterator it(xml.cbegin(), xml.cend(), vector_attribute), end; it != end; ++it) {
    out.append(last, (*it)[0].first);
    std::istringstream in((*it)[2].str());
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    std::ostringstream text;
    text << std::setprecision(17);
    for (size_t k = 0; k + 2 < v.size(); k += 3) {
      const Eigen::Vector3d r = R * Eigen::Vector3d(v[k], v[k + 1], v[k + 2]);
      text << (k ? " " : "") << r.x() + 0.0 << " " << r.y() + 0.0 << " " << r.z() + 0.0;
    }
    out += (*it)[1].str() + "=\"" + text.str() + "\"";
    last = (*it)[0].second;
  }
  out.append(last, xml.cend());
  return out;
}

Eigen::Matrix3d about(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// What a picture shows: the bounding box of the pixels that are not (near) white,
// and the centroid of the links' saturated pixels, rows counted from the bottom.
struct Picture {
  int left = 0, right = -1, bottom = 0, top = -1;
  double x = 0, y = 0;
  int width() const { return right - left + 1; }
  int height() const { return top - bottom + 1; }
};

Picture measure(const std::vector<unsigned char>& rgb, int width, int height) {
  Picture p;
  p.left = width, p.bottom = height;
  long links = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned char* c = &rgb[3 * (static_cast<size_t>(y) * width + x)];
      const int hi = std::max({c[0], c[1], c[2]}), lo = std::min({c[0], c[1], c[2]});
      if (lo < 235) {
        p.left = std::min(p.left, x), p.right = std::max(p.right, x);
        p.bottom = std::min(p.bottom, y), p.top = std::max(p.top, y);
      }
      if (hi - lo > 60) ++links, p.x += x, p.y += y;
    }
  }
  if (links) p.x /= static_cast<double>(links), p.y /= static_cast<double>(links);
  return p;
}

constexpr int kWidth = 480, kHeight = 360;

// one pose, or several as a stick diagram, drawn without the overlay
Picture draw(const std::string& xml, const std::vector<Eigen::VectorXd>& poses) {
  const ModelPtr m = load_model_from_string(xml, "acrobot");
  RenderSettings settings;
  settings.width = kWidth, settings.height = kHeight;
  OffscreenRenderer renderer(m.get(), inspect_chain(m.get()), settings);
  if (poses.size() == 1) {
    renderer.draw(poses[0]);
  } else {
    renderer.draw_poses(poses);
  }
  std::vector<unsigned char> rgb(renderer.frame_bytes());
  renderer.read(rgb.data());
  return measure(rgb, renderer.width(), renderer.height());
}

struct Turned {
  const char* what;
  std::string xml;
  Eigen::Vector3d axis;  // the hinge axis it must have
};

std::vector<Turned> turned_acrobots() {
  const std::string xml = slurp(model_path("acrobot.xml"));
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d shipped_axis = -Eigen::Vector3d::UnitY();
  // axis -y to x; then gravity -z to -y, the axis staying x
  const Eigen::Matrix3d to_x = about(z, M_PI / 2), to_y = about(x, -M_PI / 2);
  std::vector<std::pair<const char*, Eigen::Matrix3d>> turns{
      {"axis x, gravity -z", to_x},
      {"axis x, gravity -y", to_y * to_x},
      {"axis z, gravity -y", to_y},
      {"axis at 30 deg to -y, gravity -z", about(z, M_PI / 6)},
      {"turned 1 rad about (1, 2, 3)", about(Eigen::Vector3d(1, 2, 3), 1)}};
  std::vector<Turned> out;
  for (const auto& [what, R] : turns) out.push_back({what, rotated(xml, R), R * shipped_axis});
  // the model as it is but for its first body's orientation (bar and light stay)
  std::string body = xml;
  const std::string link1 = "<body name=\"link1\"";
  body.replace(body.find(link1), link1.size(), link1 + " euler=\"0 0 0.5\"");
  out.push_back({"first body turned 0.5 rad about z", body, about(z, 0.5) * shipped_axis});
  return out;
}

// the turned model's picture against the shipped one's: the same box within a few
// percent (edges antialiased under other lights), the links' centroid on the same side
void expect_same_picture(const Picture& shipped, const Picture& turned) {
  const double tol_w = std::max(3.0, 0.03 * shipped.width());
  const double tol_h = std::max(3.0, 0.03 * shipped.height());
  EXPECT_NEAR(turned.width(), shipped.width(), tol_w);
  EXPECT_NEAR(turned.height(), shipped.height(), tol_h);
  EXPECT_NEAR(turned.left, shipped.left, tol_w);
  EXPECT_NEAR(turned.bottom, shipped.bottom, tol_h);
  EXPECT_NEAR(turned.x, shipped.x, 3);
  EXPECT_NEAR(turned.y, shipped.y, 3);
}

TEST(RenderAxis, TheShippedViewIsAlongPlusYWithXToTheRight) {
  const Eigen::Matrix3d frame = view_frame(-Eigen::Vector3d::UnitY(), Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ((frame - Eigen::Matrix3d::Identity()).norm(), 0);  // right x, forward y, up z
  // axis x, gravity -y: into the picture -x, up +y, right = up x axis = -z
  const Eigen::Matrix3d f = view_frame(Eigen::Vector3d::UnitX(), Eigen::Vector3d(0, -9.81, 0));
  EXPECT_NEAR((f.col(0) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-15);
  EXPECT_NEAR((f.col(1) - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((f.col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);
}

TEST(RenderAxis, ABentPoseLooksTheSameWhateverTheHorizontalAxis) {
  const std::vector<Eigen::VectorXd> bent{vec({0.7, 1.1})};
  const Picture shipped = draw(slurp(model_path("acrobot.xml")), bent);
  // bent to the left (counter-clockwise from upright): wider than half its height
  ASSERT_GT(shipped.width(), shipped.height() / 2);
  ASSERT_LT(shipped.x, kWidth / 2.0);
  for (const Turned& t : turned_acrobots()) {
    SCOPED_TRACE(t.what);
    const ModelPtr m = load_model_from_string(t.xml, t.what);
    ASSERT_NEAR((inspect_chain(m.get()).axis - t.axis).norm(), 0, 1e-12);
    const Picture turned = draw(t.xml, bent);
    EXPECT_GT(turned.width(), 60) << "drawn edge-on";
    expect_same_picture(shipped, turned);
  }
}

TEST(RenderAxis, AStickDiagramLooksTheSameWhateverTheHorizontalAxis) {
  // eight poses around the bar, the second link bent
  std::vector<Eigen::VectorXd> poses;
  for (int k = 0; k < 8; ++k) poses.push_back(vec({2 * M_PI * k / 8, 0.8}));
  const Picture shipped = draw(slurp(model_path("acrobot.xml")), poses);
  ASSERT_GT(shipped.width(), shipped.height() / 2);
  for (const Turned& t : turned_acrobots()) {
    SCOPED_TRACE(t.what);
    expect_same_picture(shipped, draw(t.xml, poses));
  }
}

}  // namespace
}  // namespace gymsim
