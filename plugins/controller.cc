#include "plugins/controller.h"

#include <stdexcept>

#include "plugins/composite_controller.h"
#include "plugins/ddfc_controller.h"

namespace gymsim {
namespace {

// controller = none: free motion, zero input at every crossing
class FreeMotion final : public Controller {
 public:
  explicit FreeMotion(int nu) : nu_(nu) {}
  std::string name() const override { return "none"; }
  Hold on_section(long, const Crossing&) override {
    Hold h;
    h.u = Eigen::VectorXd::Zero(nu_);
    return h;
  }

 private:
  int nu_;
};

}  // namespace

StepSample sample_step_law(Controller& controller, Simulator& sim) {
  StepSample s;
  const mjData* stages = sim.begin_step();
  if (!stages) {
    s.status = "diverged";
    s.message = sim.divergence();
    return s;
  }
  s.u = controller.on_step({sim.time(), sim.qpos(), sim.qvel(), *stages});
  if (!controller.stop_reason().empty()) {
    s.status = "stopped";
    s.message = controller.stop_reason();
    return s;
  }
  sim.set_ctrl(s.u);
  return s;
}

std::unique_ptr<Controller> make_controller(const Scenario& scenario) {
  const std::string& name = scenario.params.text("controller");
  if (name == "none") return std::make_unique<FreeMotion>(scenario.model->nu);
  if (name == "ddfc") return make_ddfc_controller(scenario);
  if (name == "composite") return make_composite_controller(scenario);
  throw std::invalid_argument("controller '" + name + "' is not available");
}

}  // namespace gymsim
