// Reading PNG files back (the tests' check of what gymsim drew).
#pragma once

#include <string>
#include <vector>

namespace gymsim::testing {

struct RgbImage {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;  // rows from the top, 3 bytes a pixel
};

// Reads any PNG as 8-bit RGB; throws std::runtime_error "cannot read PATH: reason".
RgbImage read_png(const std::string& path);

}  // namespace gymsim::testing
