#include "plugins/control/controller.h"

namespace gymsim {

Controller::Controller(std::string name, std::string title, Law law,
                       std::unique_ptr<RunObserver> summary, std::vector<ControllerSignal> signals)
    : name_(std::move(name)),
      title_(std::move(title)),
      law_(std::move(law)),
      summary_(std::move(summary)),
      signals_(std::move(signals)) {}

ControlLaw Controller::law() const {
  if (!law_) return std::monostate{};
  return std::visit([](const auto& law) -> ControlLaw { return law.get(); }, *law_);
}

bool Controller::acts_at_sections() const {
  return law_ && std::holds_alternative<std::unique_ptr<SectionLaw>>(*law_);
}

RunResult run_controller(const RunSpec& spec, Controller& controller, const Observers& others,
                         const Progress& progress) {
  Observers observers;
  observers.reserve(others.size() + 1);
  if (controller.summary()) observers.push_back(controller.summary());
  for (RunObserver* o : others) observers.push_back(o);
  RunResult result = run_closed_loop(spec, controller.law(), observers, progress);
  result.controller_name = controller.name();
  return result;
}

}  // namespace gymsim
