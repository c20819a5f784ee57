// DDFC as gymsim knows it (control/controller.h): `controller = ddfc`, the ddfc.* parameters,
// and the controller made from them: the design (ddfc_design.h, ddfc_auto_design.h) on the
// plant or on the model ddfc.design_model names, then the law and its summary observer
// (ddfc_runtime.h).
#pragma once

#include "plugins/base/parameters.h"
#include "plugins/control/controller.h"
#include "plugins/control/ddfc/ddfc_design.h"

namespace gymsim {

const ControllerModule& ddfc_module();

// The ddfc.* parameters that are set, over DdfcSettings' defaults; orbit_qd1 is initial_qd1
// unless ddfc.orbit_qd1 is set, tau five model timesteps (linearize.h: pulse_length) unless
// ddfc.tau is.
DdfcSettings read_ddfc_settings(const Parameters& p, double initial_qd1, double timestep);

}  // namespace gymsim
