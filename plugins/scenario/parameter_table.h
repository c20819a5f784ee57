// Every parameter gymsim knows, in one table: the scenario's own (controller, initial.*,
// section.*, run.*, the model.<body>.* patterns), then each controller's (its module lists them,
// control/registry.h). Each is bound to the field of the settings struct it fills, whose
// default is the struct's own: Section (sim/simulator.h), ClosedLoopSettings
// (sim/closed_loop.h) and each controller's settings.
//
// A new parameter is a field with its default in its struct plus one binding line beside its
// peers (base/parameter_binding.h) giving its name, units, range and meaning; the checks,
// overrides, sweeps, the summary's "settings" and docs/parameters.md (gymsim parameters) all
// follow from that line.
#pragma once

#include <string>

#include "plugins/base/parameters.h"
#include "plugins/sim/closed_loop.h"
#include "plugins/sim/simulator.h"

namespace gymsim {

const ParameterTable& parameter_table();

// The section.* parameters that are set over Section's defaults (level: top_angle when unset),
// checked for a chain of n links; errors name the parameter.
Section read_section(const Parameters& p, double top_angle, int n);
// run.*
ClosedLoopSettings read_closed_loop(const Parameters& p);

// The table as docs/parameters.md lists it: one row per parameter, | name | default | units |
// meaning |, under its header.
std::string parameter_table_markdown();

}  // namespace gymsim
