// Composite control as gymsim knows it (control/controller.h): `controller = composite`, the
// composite.* parameters, and the controller made from them: the law of composite_runtime.h
// designed on the plant (composite_design.h), its summary observer, and the signal it shows,
// its distance to the target.
#pragma once

#include "plugins/base/parameters.h"
#include "plugins/control/composite/composite_design.h"
#include "plugins/control/controller.h"

namespace gymsim {

const ControllerModule& composite_module();

// the composite.* parameters that are set, over CompositeSettings' defaults
CompositeSettings read_composite_settings(const Parameters& p);

}  // namespace gymsim
