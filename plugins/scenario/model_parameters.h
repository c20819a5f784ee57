// model.<body>.mass, model.<body>.com and model.<body>.inertia: a body's inertial numbers as
// scenario parameters (the patterns are in scenario/parameter_table.cc).
//
// They are set on a fresh copy of the model as loaded (mujoco/body_inertia.h), so that the
// values replace the file's and never accumulate: a sweep's points each start from the file.
#pragma once

#include <mujoco/mujoco.h>

#include "plugins/base/parameters.h"
#include "plugins/mujoco/mujoco_handles.h"

namespace gymsim {

// Tells `p` the bodies of `m` (the world aside) and their values in `m`, the defaults.
void register_model_parameters(const mjModel* m, Parameters& p);

// A copy of `loaded` with the model.* values set in `p`. Throws std::invalid_argument naming the
// parameter for numbers MuJoCo's compiler refuses on a moving body: a mass or a moment of
// inertia below mjMINVAL (1e-15), moments that break I1 + I2 >= I3.
ModelPtr model_with_parameters(const mjModel* loaded, const Parameters& p);

}  // namespace gymsim
