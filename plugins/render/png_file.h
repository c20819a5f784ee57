// PNG files through libpng's simplified API, written under a temporary name and renamed when
// complete (base/atomic_file.h).
#pragma once

#include <string>

namespace gymsim {

class AtomicFile;

// Writes width * height RGB pixels (3 bytes each); bottom_up: rows run from the
// bottom of the picture (OpenGL's order). Throws std::runtime_error "cannot write PATH: reason".
void write_png(const std::string& path, int width, int height, const unsigned char* rgb,
               bool bottom_up = true);
// The same into a file opened beforehand (so a bad path fails before the work); commits it.
void write_png(AtomicFile& file, int width, int height, const unsigned char* rgb,
               bool bottom_up = true);

}  // namespace gymsim
