#include "plugins/control/registry.h"

#include "controllers/field_error.h"
#include "plugins/control/composite/composite_module.h"
#include "plugins/control/ddfc/ddfc_module.h"
#include "plugins/control/joint_pd/joint_pd_module.h"

namespace gymsim {

// A new controller: its folder, and one line here (with its header above).
const std::vector<const ControllerModule*>& controller_modules() {
  static const std::vector<const ControllerModule*> modules = {
      &ddfc_module(),
      &composite_module(),
      &joint_pd_module(),
  };
  return modules;
}

const ControllerModule* controller_module(const std::string& name) {
  if (name == "none") return nullptr;
  std::string known = "none";
  for (const ControllerModule* m : controller_modules()) {
    if (m->name == name) return m;
    known += ", " + m->name;
  }
  throw FieldError("controller", "'" + name + "' is not a controller (known: " + known + ")");
}

}  // namespace gymsim
