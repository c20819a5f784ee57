// The controller a scenario names (its `controller` parameter), designed from its parameters.
#pragma once

#include "plugins/base/progress.h"
#include "plugins/control/controller.h"
#include "plugins/scenario/scenario.h"

namespace gymsim {

// Throws std::invalid_argument / std::runtime_error with a one-line reason when the design is
// refused (an unstable DDFC design, an unstable composite target, ...). `notify` gets the
// design's news (each candidate of ddfc.design = auto).
Controller make_controller(const Scenario& scenario, const Notify& notify = {});

}  // namespace gymsim
