// Control laws written in Python, as the closed loop (plugins/sim/control_law.h) takes them.
//
//   law(t, qpos, qvel) -> n - 1 joint torques          sampled at every model step, held over it
//   obj.section(k, t, qpos, qvel) -> (torques, tau)     at each located section crossing: the
//                                   or None              pulse held for tau seconds (None: none)
//
// The loop runs with the GIL released; each call takes it. An exception the law raises stops
// the run and comes back as that exception; an answer of the wrong length, or with a value
// that is not a finite number, is a ValueError naming the step (or crossing) and the time.
#pragma once

#include <pybind11/pybind11.h>

#include "plugins/control/controller.h"

namespace gymsim::python {

namespace py = pybind11;

// A Controller named "python" around the Python law `law` (a callable, or an object with a
// section method) for a chain with nu inputs; TypeError if it is neither.
Controller python_controller(const py::object& law, int nu);

}  // namespace gymsim::python
