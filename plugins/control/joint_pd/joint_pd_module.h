// The joint PD baseline as gymsim knows it (control/controller.h): `controller = joint_pd` and
// its joint_pd.* parameters. The smallest controller there is, and the example of how one is
// added: a law (joint_pd.h), this module, one line in control/registry.cc.
#pragma once

#include "plugins/control/controller.h"

namespace gymsim {

const ControllerModule& joint_pd_module();

}  // namespace gymsim
