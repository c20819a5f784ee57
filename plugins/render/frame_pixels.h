// How a frame's pixels are laid out in memory, as the renderers read them and the video encoder
// takes them: rows without padding, each pixel 3 bytes R, G, B, or 4 bytes R, G, B, A (A
// ignored; OpenGL's own layout, read without conversion).
#pragma once

#include <cstddef>

namespace gymsim {

enum class FramePixels { rgb, rgba };

inline int bytes_per_pixel(FramePixels p) { return p == FramePixels::rgba ? 4 : 3; }

inline size_t frame_bytes(FramePixels p, int width, int height) {
  return static_cast<size_t>(bytes_per_pixel(p)) * width * height;
}

}  // namespace gymsim
