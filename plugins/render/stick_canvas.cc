#include "plugins/render/stick_canvas.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gymsim {
namespace {

// a 5x7 font: seven rows from the top, bit 4 the leftmost column
struct Glyph {
  char c;
  unsigned char rows[7];
};
constexpr Glyph kFont[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'t', {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06}},
    {'s', {0x00, 0x00, 0x0E, 0x10, 0x0E, 0x01, 0x1E}},
};

const Glyph* glyph(char c) {
  for (const Glyph& g : kFont)
    if (g.c == c) return &g;
  return nullptr;
}

// the length [lo, hi] shares with the pixel [i, i + 1]
double overlap(double lo, double hi, int i) {
  return std::max(0.0, std::min(hi, i + 1.0) - std::max(lo, static_cast<double>(i)));
}

}  // namespace

StickCanvas::StickCanvas(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("StickCanvas: " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not a positive size");
  }
  rgb_.assign(static_cast<size_t>(3) * width * height, 255);
}

void StickCanvas::clear(const Eigen::Vector3f& colour) {
  unsigned char c[3];
  for (int k = 0; k < 3; ++k)
    c[k] = static_cast<unsigned char>(std::lround(255 * std::clamp(colour[k], 0.0f, 1.0f)));
  if (c[0] == c[1] && c[1] == c[2]) {
    std::fill(rgb_.begin(), rgb_.end(), c[0]);
    return;
  }
  for (size_t i = 0; i < rgb_.size(); i += 3) std::copy(c, c + 3, &rgb_[i]);
}

void StickCanvas::line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double width,
                       const Eigen::Vector3f& colour, float opacity) {
  if (!(width > 0)) return;
  // thinner than a pixel: a pixel wide, fainter by as much (a dot by its area)
  const double radius = std::max(0.5 * width, 0.5);
  const double thin = std::min(width, 1.0);
  const double fainter = a == b ? thin * thin : thin;
  capsule(a, b, radius, colour, opacity * static_cast<float>(fainter));
}

void StickCanvas::disc(const Eigen::Vector2d& centre, double radius, const Eigen::Vector3f& colour,
                       float opacity) {
  line(centre, centre, 2 * radius, colour, opacity);
}

// Every pixel of the capsule's box: its coverage from the distance of its centre to the segment.
void StickCanvas::capsule(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius,
                          const Eigen::Vector3f& colour, float opacity) {
  if (!a.allFinite() || !b.allFinite() || !(opacity > 0)) return;
  const double reach = radius + 1;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x(), b.x()) - reach)));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(std::max(a.x(), b.x()) + reach)));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y(), b.y()) - reach)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(std::max(a.y(), b.y()) + reach)));
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  const float alpha = std::min(opacity, 1.0f);
  float c[3];
  for (int k = 0; k < 3; ++k) c[k] = 255 * std::clamp(colour[k], 0.0f, 1.0f);
  for (int y = y0; y <= y1; ++y) {
    unsigned char* row = &rgb_[3 * static_cast<size_t>(y) * width_];
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double s = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
      const double d = (p - a - s * ab).norm() - radius;
      const double coverage = std::clamp(0.5 - d, 0.0, 1.0);
      if (coverage <= 0) continue;
      const float w = alpha * static_cast<float>(coverage);
      unsigned char* px = row + 3 * x;
      for (int k = 0; k < 3; ++k)
        px[k] = static_cast<unsigned char>(px[k] + (c[k] - px[k]) * w + 0.5f);
    }
  }
}

void StickCanvas::box(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                      const Eigen::Vector3f& colour, float opacity) {
  if (!lo.allFinite() || !hi.allFinite() || !(opacity > 0)) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(lo.x())));
  const int x1 = std::min(width_ - 1, static_cast<int>(std::ceil(hi.x())));
  const int y0 = std::max(0, static_cast<int>(std::floor(lo.y())));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(hi.y())));
  const float alpha = std::min(opacity, 1.0f);
  for (int y = y0; y <= y1; ++y) {
    const double cy = overlap(lo.y(), hi.y(), y);
    for (int x = x0; x <= x1; ++x) {
      const float w = alpha * static_cast<float>(cy * overlap(lo.x(), hi.x(), x));
      if (w <= 0) continue;
      unsigned char* px = &rgb_[3 * (static_cast<size_t>(y) * width_ + x)];
      for (int k = 0; k < 3; ++k) {
        const float c = 255 * std::clamp(colour[k], 0.0f, 1.0f);
        px[k] = static_cast<unsigned char>(px[k] + (c - px[k]) * w + 0.5f);
      }
    }
  }
}

void StickCanvas::text(const std::string& text, const Eigen::Vector2d& top_left, double cell,
                       const Eigen::Vector3f& colour) {
  for (size_t i = 0; i < text.size(); ++i) {
    const Glyph* g = glyph(text[i]);
    if (!g) continue;
    const double left = top_left.x() + 6 * cell * static_cast<double>(i);
    for (int row = 0; row < 7; ++row) {
      for (int col = 0; col < 5; ++col) {
        if (!(g->rows[row] & (0x10 >> col))) continue;
        const Eigen::Vector2d lo(left + col * cell, top_left.y() - (row + 1) * cell);
        box(lo, lo + Eigen::Vector2d(cell, cell), colour);
      }
    }
  }
}

Eigen::Vector3f StickCanvas::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_)
    throw std::out_of_range("StickCanvas::pixel: outside the picture");
  const unsigned char* px = &rgb_[3 * (static_cast<size_t>(y) * width_ + x)];
  return Eigen::Vector3f(px[0], px[1], px[2]) / 255.0f;
}

}  // namespace gymsim
