// Your own MuJoCo loop with a gymsim controller: load a scenario with mj_loadXML, design its
// controller for that model, then plain mj_step with the controller's input written before
// each step.
//
//   embed_example [SCENARIO] [SECONDS] [name=value ...]
//
// SCENARIO defaults to the installed GRM-II scenario of paper 1's Table 4 (DDFC).
#include <gymsim/embed.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::string scenario =
      argc > 1 ? argv[1] : std::string(GYMSIM_MODELS) + "/scenarios/ddfc-grm2.xml";
  const double seconds = argc > 2 ? std::atof(argv[2]) : 120;
  const std::vector<std::string> overrides(argv + std::min(argc, 3), argv + argc);

  char error[1000] = "";
  std::unique_ptr<mjModel, decltype(&mj_deleteModel)> m(
      mj_loadXML(scenario.c_str(), nullptr, error, sizeof error), mj_deleteModel);
  if (!m) {
    std::fprintf(stderr, "embed_example: %s: %s\n", scenario.c_str(), error);
    return 1;
  }
  std::unique_ptr<mjData, decltype(&mj_deleteData)> d(mj_makeData(m.get()), mj_deleteData);
  try {
    auto controller = gymsim::EmbeddedController::from_scenario(scenario, m.get(), overrides);
    controller.set_initial_state(m.get(), d.get());
    while (d->time < seconds && !controller.converged() && controller.stopped().empty()) {
      controller.control(m.get(), d.get());  // d->ctrl for this step
      mj_step(m.get(), d.get());
    }
    std::printf("gymsim %s: %s after %.3f s (%ld section crossings, step_norm %.3g)\n",
                gymsim::version(), controller.converged() ? "converged" : "not converged", d->time,
                controller.sections(), controller.step_norm());
    std::printf("%s\n", controller.summary_json().c_str());
    return controller.converged() ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_example: %s\n", e.what());
    return 1;
  }
}
