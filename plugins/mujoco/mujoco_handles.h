// RAII owners for MuJoCo's model and data, and checked loading.
//
// Every mj_make*/mj_load* in gymsim goes through these so that each handle has
// exactly one matching free. Errors become exceptions with a one-line message.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace gymsim {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Loads an MJCF file; throws std::runtime_error "cannot load PATH: reason" (malformed XML,
// compiler error) on one line, FileError for a file that cannot be read. Its includes and asset
// files are taken relative to the file that holds them (mujoco/mjcf_includes.h), and errors name
// the included file and line they come from. A URDF is loaded as MuJoCo translates it, with
// motors where it has none (mujoco/urdf.h); other roots go to MuJoCo as they are.
ModelPtr load_model(const std::string& path);

// Loads MJCF from a string (tests, genmodel's self-check). `label` names it in errors.
ModelPtr load_model_from_string(const std::string& xml, const std::string& label);

// Deep copy, so that each simulator may change its own opt.timestep.
ModelPtr copy_model(const mjModel* m);

DataPtr make_data(const mjModel* m);

// An error MuJoCo raised (mju_error): "mujoco error: what it said", on one line.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs MuJoCo's handlers: an error throws MujocoError (MuJoCo's error handler must not
// return, and a library must not exit); a warning is kept, per thread, for
// last_mujoco_warning(). Idempotent and thread-safe.
void install_mujoco_handlers();

// MuJoCo's message on one line: its lines ("Error: ...\nObject name = ...") joined by ';',
// without the "Error: " in front.
std::string one_line(std::string message);

// The last MuJoCo warning raised on this thread ("" if none).
std::string last_mujoco_warning();

}  // namespace gymsim
