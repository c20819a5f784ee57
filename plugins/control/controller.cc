#include "plugins/control/controller.h"

namespace gymsim {

const char* to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::none:
      return "none";
    case ControllerKind::ddfc:
      return "ddfc";
    case ControllerKind::composite:
      return "composite";
  }
  return "?";
}

ControlLaw Controller::law() const {
  if (section_law) return section_law.get();
  if (step_law) return step_law.get();
  return std::monostate{};
}

Observers Controller::observers(Observers others) const {
  if (report) others.push_back(report.get());
  return others;
}

}  // namespace gymsim
