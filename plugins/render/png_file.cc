#include "plugins/render/png_file.h"

#include <png.h>

#include <cstring>
#include <stdexcept>

#include "plugins/base/atomic_file.h"

namespace gymsim {
namespace {

// png_image owns libpng's state until png_image_free
struct PngImage {
  png_image image;
  PngImage() {
    std::memset(&image, 0, sizeof image);
    image.version = PNG_IMAGE_VERSION;
  }
  ~PngImage() { png_image_free(&image); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
};

}  // namespace

void write_png(const std::string& path, int width, int height, const unsigned char* rgb,
               bool bottom_up) {
  AtomicFile file(path);
  write_png(file, width, height, rgb, bottom_up);
}

void write_png(AtomicFile& file, int width, int height, const unsigned char* rgb, bool bottom_up) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("write_png: empty image");
  PngImage png;
  png.image.width = static_cast<png_uint_32>(width);
  png.image.height = static_cast<png_uint_32>(height);
  png.image.format = PNG_FORMAT_RGB;
  // a negative stride tells libpng the rows run bottom-up
  const png_int_32 stride = (bottom_up ? -1 : 1) * 3 * width;
  // encoded in memory, then written by the file: a full disk or `ulimit -f` is reported as the
  // CSV and MP4 writers report it ("File too large"), not as libpng's "Write Error"
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png.image, size, 0, rgb, stride, nullptr))
    throw std::runtime_error("cannot write " + file.path() + ": " + png.image.message);
  std::string bytes(size, '\0');
  if (!png_image_write_to_memory(&png.image, bytes.data(), &size, 0, rgb, stride, nullptr))
    throw std::runtime_error("cannot write " + file.path() + ": " + png.image.message);
  bytes.resize(size);
  file.write(bytes);
  file.commit();
}

}  // namespace gymsim
