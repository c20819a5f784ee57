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

ControlLaw Controller::law() {
  if (section_law) return section_law.get();
  if (step_law) return step_law.get();
  return std::monostate{};
}

RunResult run_controller(const RunSpec& spec, Controller& controller, const Observers& others,
                         const Progress& progress) {
  Observers observers;
  observers.reserve(others.size() + 1);
  if (controller.report) observers.push_back(controller.report.get());
  for (RunObserver* o : others) observers.push_back(o);
  return run_closed_loop(spec, controller.law(), observers, progress);
}

}  // namespace gymsim
