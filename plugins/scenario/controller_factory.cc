#include "plugins/scenario/controller_factory.h"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "plugins/control/composite_runtime.h"
#include "plugins/control/ddfc_auto_design.h"
#include "plugins/control/ddfc_runtime.h"
#include "plugins/scenario/parameter_table.h"

namespace gymsim {
namespace {

// ddfc.design_model: the file, relative to the scenario's folder as its includes are, loaded
// bare (its own model.* entries are not read: the design model is nominal) and checked to be a
// chain the plant's section and coordinates mean the same in
Scenario design_model(const Scenario& plant, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(file).is_absolute()
                            ? fs::path(file)
                            : (fs::path(plant.path).parent_path() / file).lexically_normal();
  Scenario design;
  try {
    design = load_robot(path.string());
  } catch (const std::exception& e) {
    throw std::invalid_argument("parameter ddfc.design_model: " + std::string(e.what()));
  }
  const ChainInfo &a = design.chain, &b = plant.chain;
  if (a.n != b.n || a.convention != b.convention) {
    throw std::invalid_argument(
        "parameter ddfc.design_model: " + path.string() + " is a chain of " + std::to_string(a.n) +
        " links in the " + to_string(a.convention) + " convention, the plant " + plant.path +
        " one of " + std::to_string(b.n) + " in the " + to_string(b.convention) +
        " convention; a design carries over only between chains of the same links and section");
  }
  return design;
}

Controller make_ddfc(const Scenario& sc, const Notify& notify) {
  const DdfcSettings s = read_ddfc(sc.params, sc.initial_qvel()[0]);
  std::shared_ptr<const Scenario> other;
  if (!s.design_model.empty())
    other = std::make_shared<const Scenario>(design_model(sc, s.design_model));
  const Scenario& on = other ? *other : sc;
  const mjModel* m = on.model.get();
  DdfcDesign d;
  if (s.design == DdfcDesignKind::automatic) {
    // the candidates are tried on the model designed on: a design knows only its model
    const DdfcTrial trial{sc.initial_qpos(), sc.initial_qvel()};
    d = design_ddfc_auto(m, on.chain, sc.section(), s, trial, notify);
  } else {
    d = design_ddfc(m, on.chain, sc.section(), s);
  }
  if (other) {
    // the law runs on the plant: its actuators' ranges bind the pulses
    check_input_limit(sc.chain, s.u_max, "ddfc.u_max");
    d.u_lower = sc.chain.u_lower;
    d.u_upper = sc.chain.u_upper;
    d.model = other->path;
    assess_on_plant(d, sc.model.get(), sc.chain, sc.section());
  }
  FastRedesign redesign;
  if (d.fast && s.fast_redesign) {
    // on the model designed on, which lives as long as the law: the plant outlives its run, the
    // design model is shared with the law
    const DdfcDesign base = d;
    const Section section = sc.section();
    redesign = [other, m, chain = on.chain, section, base](const Eigen::VectorXd& x) {
      return fast_stage_at(base, m, chain, section, x);
    };
  }
  return make_ddfc_controller(d, std::move(redesign));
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
