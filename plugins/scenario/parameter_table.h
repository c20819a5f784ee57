// Every parameter gymsim knows, each bound to the field of the settings struct it fills, and
// the typed settings read from a scenario's parameters.
//
// The defaults are those structs' own: Section (sim/simulator.h), ClosedLoopSettings
// (sim/closed_loop.h), DdfcSettings (control/ddfc_design.h), CompositeSettings
// (control/composite_design.h) and CompositeParams (controllers/composite_law.h). A new
// parameter is a field with its default in its struct plus one line in parameter_table.cc
// giving its name, units, range and meaning; the table, the checks, overrides, sweeps and the
// summary's "settings" all follow from that line.
#pragma once

#include "plugins/control/composite_design.h"
#include "plugins/control/controller.h"
#include "plugins/control/ddfc_design.h"
#include "plugins/scenario/parameters.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

// Each reads the parameters that are set over the struct's defaults; a default that depends
// on the model or the start is passed in.
ControllerKind read_controller_kind(const Parameters& p);
Section read_section(const Parameters& p, double top_angle);  // level: top_angle when unset
ClosedLoopSettings read_closed_loop(const Parameters& p);
DdfcSettings read_ddfc(const Parameters& p, double initial_qd1);  // orbit_qd1: initial_qd1
CompositeSettings read_composite(const Parameters& p);

}  // namespace gymsim
