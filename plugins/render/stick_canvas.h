// A small anti-aliased 2-D rasterizer into an RGB buffer (Eigen and std only): thick lines with
// round caps, filled discs, boxes and a 5x7 pixel font for numbers.
//
// Coordinates are pixels, x to the right and y up from the picture's bottom-left corner; pixel
// (i, j) is the square [i, i + 1] x [j, j + 1], its centre (i + 0.5, j + 0.5). A shape covers a
// pixel by 0.5 - d clamped to [0, 1], d the signed distance from the pixel's centre to the
// shape's edge (the area a straight edge cuts from the pixel box, along an axis), and is blended
// over what is there by that coverage times its opacity (a round outline gets pi / 12 of a pixel
// more ink than its area). Shapes thinner than a pixel are drawn one pixel wide, fainter by
// their width (a dot by its width squared). Rows are stored bottom first
// (OpenGL's order, as VideoEncoder and write_png take them by default).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace gymsim {

class StickCanvas {
 public:
  // throws std::invalid_argument unless width and height are positive
  StickCanvas(int width, int height);

  // every pixel the colour (RGB in [0, 1])
  void clear(const Eigen::Vector3f& colour);
  // a line `width` pixels wide from a to b with round caps (a capsule; a disc when a == b)
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
            const Eigen::Vector3f& colour, float opacity = 1);
  void disc(const Eigen::Vector2d& centre, double radius, const Eigen::Vector3f& colour,
            float opacity = 1);
  // the box [lo.x, hi.x] x [lo.y, hi.y], each pixel covered by the area it shares with it
  void box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector3f& colour,
           float opacity = 1);
  // text of digits, '.', '-', '=', ' ', 't', 's' and ':' in a 5x7 font, a font pixel `cell`
  // pixels wide, its top-left corner at top_left (other characters are left blank)
  void text(const std::string& text, const Eigen::Vector2d& top_left, double cell,
            const Eigen::Vector3f& colour);

  int width() const { return width_; }
  int height() const { return height_; }
  // width * height * 3 bytes of RGB, bottom row first
  const std::vector<unsigned char>& rgb() const { return rgb_; }
  // the pixel's colour in [0, 1]; (0, 0) is the bottom-left pixel
  Eigen::Vector3f pixel(int x, int y) const;

 private:
  void capsule(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius,
               const Eigen::Vector3f& colour, float opacity);

  int width_, height_;
  std::vector<unsigned char> rgb_;
};

}  // namespace gymsim
