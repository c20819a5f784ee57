#include "tests/support/png_reader.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

namespace gymsim::testing {

RgbImage read_png(const std::string& path) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    throw std::runtime_error("cannot read " + path + ": " + image.message);
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  const bool ok = png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr);
  const std::string message = image.message;
  png_image_free(&image);
  if (!ok) throw std::runtime_error("cannot read " + path + ": " + message);
  return out;
}

}  // namespace gymsim::testing
