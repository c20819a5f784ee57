// A controller ready to run: its control law (sim/control_law.h) and the observer that reports
// on it (summary keys, the law's own convergence criterion), made together at start-up.
//
// The law is what the closed loop calls; the report only watches the loop and completes the
// result at its end, so a run of a controller goes through run_controller, which passes both.
// A Controller is used for one run: its law's state (DDFC's compensator state, say) moves on.
#pragma once

#include <memory>
#include <vector>

#include "plugins/sim/closed_loop.h"
#include "plugins/sim/control_law.h"

namespace gymsim {

enum class ControllerKind {
  none,       // free motion, zero input
  ddfc,       // dynamic delayed feedback control, paper 1 (control/ddfc_runtime.h)
  composite,  // composite control, paper 2 (control/composite_runtime.h)
};
const char* to_string(ControllerKind kind);

struct Controller {
  ControllerKind kind = ControllerKind::none;
  std::unique_ptr<SectionLaw> section_law;  // DDFC: acts at crossings
  std::unique_ptr<StepLaw> step_law;        // composite: sampled every step
  std::unique_ptr<RunObserver> report;      // may be empty (free motion)

  // the law as the closed loop takes it
  ControlLaw law();
};

// The closed loop (run_closed_loop) with the controller's law, its report first among the
// observers (so the others see in end() the result the report completed), then `others`.
RunResult run_controller(const RunSpec& spec, Controller& controller, const Observers& others = {},
                         const Progress& progress = {});

}  // namespace gymsim
