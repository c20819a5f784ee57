#include "plugins/scenario/controller_factory.h"

#include "plugins/control/composite_runtime.h"
#include "plugins/control/ddfc_auto_design.h"
#include "plugins/control/ddfc_runtime.h"
#include "plugins/scenario/parameter_table.h"

namespace gymsim {
namespace {

Controller make_ddfc(const Scenario& sc, const Notify& notify) {
  const DdfcSettings s = read_ddfc(sc.params, sc.initial_qvel()[0]);
  const mjModel* m = sc.model.get();
  if (s.design == DdfcDesignKind::automatic) {
    const DdfcTrial trial{sc.initial_qpos(), sc.initial_qvel()};
    return make_ddfc_controller(design_ddfc_auto(m, sc.chain, sc.section(), s, trial, notify));
  }
  return make_ddfc_controller(design_ddfc(m, sc.chain, sc.section(), s));
}

}  // namespace

Controller make_controller(const Scenario& scenario, const Notify& notify) {
  switch (scenario.controller()) {
    case ControllerKind::none:
      return {};
    case ControllerKind::ddfc:
      return make_ddfc(scenario, notify);
    case ControllerKind::composite:
      return make_composite_controller(scenario.model.get(), scenario.chain,
                                       read_composite(scenario.params));
  }
  return {};
}

}  // namespace gymsim
