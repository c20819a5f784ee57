#include "plugins/mujoco/mujoco_handles.h"

#include <algorithm>
#include <array>
#include <mutex>
#include <stdexcept>
#include <string>

#include "plugins/mujoco/mjcf_includes.h"
#include "plugins/mujoco/urdf.h"

namespace gymsim {
namespace {

// MuJoCo's error handler must not return (its caller goes on with bad state): it throws, and
// the exception unwinds through MuJoCo's C frames (built with unwind tables, as Debian builds
// it; tests/bad_input_test.cc checks it). The mjData it was working on is left to its owner,
// which deletes it or, between steps, gives back its scratch stack (sim/simulator.cc).
void on_mujoco_error(const char* msg) { throw MujocoError("mujoco error: " + one_line(msg)); }

thread_local std::string last_warning;

// warnings (an unstable simulation, say) are kept, not printed: the Simulator
// turns the condition into its own one-line message and status
void on_mujoco_warning(const char* msg) { last_warning = one_line(msg); }

// MJCF text => model through a one-file VFS (MuJoCo 2.2 loads from files or a VFS): no temp
// file, and MuJoCo's model directory is empty. nullptr and `error` if MuJoCo refuses it.
ModelPtr compile(const std::string& xml, const std::string& label, std::string& error) {
  struct VfsDeleter {
    void operator()(mjVFS* v) const {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  const std::string name = "gymsim_string_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("cannot load " + label + ": VFS is full");
  }
  const int i = mj_findFileVFS(vfs.get(), name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[i]));
  std::array<char, 1024> buffer{};
  last_warning.clear();
  ModelPtr m(mj_loadXML(name.c_str(), vfs.get(), buffer.data(), static_cast<int>(buffer.size())));
  if (!m) error = buffer.data();
  // MuJoCo 2.2 warns of a NaN in the XML and reads some of them (a body pos) as 0
  if (m && last_warning.find("NaN") != std::string::npos) {
    error = "it contains a NaN (MuJoCo would read some as 0)";
    m.reset();
  }
  return m;
}

// files MuJoCo reads as they are (URDF): MuJoCo resolves their paths
ModelPtr load_file(const std::string& path) {
  std::array<char, 1024> error{};
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!m) throw std::runtime_error("cannot load " + path + ": " + one_line(error.data()));
  return m;
}

}  // namespace

std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  if (s.rfind("Error: ", 0) == 0) s.erase(0, 7);
  return s;
}

std::string last_mujoco_warning() { return last_warning; }

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_mujoco_error;
    mju_user_warning = on_mujoco_warning;
  });
}

ModelPtr load_model(const std::string& path) {
  install_mujoco_handlers();
  const ExpandedMjcf e = expand_mjcf(path);
  if (!e.mjcf && is_urdf(path)) return load_model_from_string(urdf_to_mjcf(path).xml, path);
  if (!e.mjcf) return load_file(path);
  std::string error;
  ModelPtr m = compile(e.xml, path, error);
  if (!m) throw std::runtime_error("cannot load " + path + ": " + e.locate(one_line(error)));
  return m;
}

ModelPtr load_model_from_string(const std::string& xml, const std::string& label) {
  install_mujoco_handlers();
  std::string error;
  ModelPtr m = compile(xml, label, error);
  if (!m) throw std::runtime_error("cannot load " + label + ": " + one_line(error));
  return m;
}

ModelPtr copy_model(const mjModel* m) {
  ModelPtr copy(mj_copyModel(nullptr, m));
  if (!copy) throw std::runtime_error("cannot copy model");
  return copy;
}

DataPtr make_data(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  if (!d) throw std::runtime_error("cannot allocate mjData");
  return d;
}

}  // namespace gymsim
