// The controllers gymsim knows, each a folder of control/ with its module (control/controller.h).
#pragma once

#include <string>
#include <vector>

#include "plugins/control/controller.h"

namespace gymsim {

// every registered module, in the order help texts list them
const std::vector<const ControllerModule*>& controller_modules();

// the module named `name`, nullptr for "none" (free motion); FieldError (`controller`) for a
// name no module has
const ControllerModule* controller_module(const std::string& name);

}  // namespace gymsim
