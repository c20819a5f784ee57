// MJCF includes and asset files taken relative to the file that holds them.
//
// MuJoCo 2.2 takes every include and asset file relative to the top file's directory; here each
// is taken relative to the file that holds it, so that a model keeps its meaning when a file
// elsewhere includes it:
//   <include file>      relative to the including file; a cycle is an error
//   mesh, hfield, skin  under <compiler meshdir>, else the holding file's directory
//   texture             the same with texturedir
//   meshdir/texturedir  a relative one is relative to the file holding that <compiler>
// The expanded document is one text with these paths made absolute, which MuJoCo compiles
// (mujoco_handles.h: load_model); each of its lines is traced back to the file and line it came
// from, so that MuJoCo's errors can name them.
#pragma once

#include <filesystem>
#include <map>
#include <string>

namespace gymsim {

// where a line of the expanded text was written
struct MjcfOrigin {
  std::filesystem::path file;
  int line = 0;
};

struct ExpandedMjcf {
  bool mjcf = true;  // false: the root is not <mujoco> (URDF): MuJoCo reads the file as it is
  std::string xml;   // the expanded text (mjcf only)
  std::filesystem::path top;        // the file expanded, absolute
  std::map<int, MjcfOrigin> lines;  // line of xml => where it was written

  // `message` (MuJoCo's, about the text) with each "line N" told as the line of the file
  // written, "line N of FILE" for an included file
  std::string locate(const std::string& message) const;
};

// Reads and expands `path`. Throws FileError "cannot load PATH: why" for a file that cannot be
// read (its errno), std::runtime_error "cannot load PATH: why" for malformed XML, a missing
// include (naming the file it was included from) or an include cycle.
ExpandedMjcf expand_mjcf(const std::string& path);

}  // namespace gymsim
