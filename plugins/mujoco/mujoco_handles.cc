#include "plugins/mujoco/mujoco_handles.h"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <stdexcept>

#include "plugins/base/exit_status.h"

namespace gymsim {
namespace {

// MuJoCo's messages span lines ("Error: ...\nObject name = ..."); fold them.
std::string one_line(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ';';
  }
  if (s.rfind("Error: ", 0) == 0) s.erase(0, 7);
  return s;
}

// MuJoCo's error handler must not return (its caller goes on with bad state), so the one
// error the library prints itself is this line before it exits
void on_mujoco_error(const char* msg) {
  std::fprintf(stderr, "gymsim: mujoco error: %s\n", one_line(msg).c_str());
  std::exit(kExitUsage);
}

thread_local std::string last_warning;

// warnings (an unstable simulation, say) are kept, not printed: the Simulator
// turns the condition into its own one-line message and status
void on_mujoco_warning(const char* msg) { last_warning = one_line(msg); }

}  // namespace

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
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw std::runtime_error("cannot load " + path + ": no such file");
  }
  std::array<char, 1024> error{};
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!m) throw std::runtime_error("cannot load " + path + ": " + one_line(error.data()));
  return m;
}

ModelPtr load_model_from_string(const std::string& xml, const std::string& label) {
  install_mujoco_handlers();
  // MuJoCo 2.2 loads from files or a VFS; a VFS keeps this free of temp files.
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
  std::array<char, 1024> error{};
  ModelPtr m(mj_loadXML(name.c_str(), vfs.get(), error.data(), static_cast<int>(error.size())));
  if (!m) throw std::runtime_error("cannot load " + label + ": " + one_line(error.data()));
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
