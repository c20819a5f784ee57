#include "python/docs.h"

#include <fmt/format.h>

#include "plugins/analysis/linearize.h"
#include "plugins/analysis/lyapunov.h"
#include "plugins/analysis/periodic_orbit.h"
#include "plugins/batch/sweep.h"
#include "plugins/mujoco/model_builder.h"
#include "plugins/render/recorder.h"
#include "plugins/render/stick_diagram.h"
#include "plugins/scenario/scenario_run.h"

namespace gymsim::python {

std::string Docs::describe(const CommandDoc& command, const std::vector<Argument>& arguments,
                           const std::string& returns) {
  std::string doc = command.description + " (gymsim " + command.name + ")\n\nArguments:\n";
  for (const Argument& a : arguments) {
    std::string text;
    if (!a.argument.empty()) text = command[a.argument];
    if (!a.text.empty()) text += (text.empty() ? "" : "; ") + a.text;
    doc += fmt::format("  {:<13} {}\n", a.name, text);
  }
  return doc + "\nReturns " + returns + "\n";
}

namespace {

const char* const kSet = "a dict {name: value}, a value a number, bool, string or sequence";
const char* const kController =
    "None: the scenario's own. A callable law(t, qpos, qvel) -> n-1 joint torques, sampled at "
    "every model step and held over it; or an object whose section(k, t, qpos, qvel) method "
    "answers each located section crossing with (torques, duration) or None";
const char* const kProgress = "progress lines on sys.stderr";
const char* const kRaises =
    "Raises ValueError for bad input, FileNotFoundError for a missing file, gymsim.Diverged "
    "(gymsim.Stopped, gymsim.Escaped) for a run that did not end ok, with its result as .result.";

}  // namespace

std::string Docs::run() const {
  return describe(run_doc(),
                  {{"scenario", "scenario", ""},
                   {"duration", "duration", ""},
                   {"set", "set", kSet},
                   {"controller", "", kController},
                   {"progress", "", kProgress}},
                  std::string("an object with .summary (the dict of summary.json), .trajectory "
                              "(numpy arrays t (N,), qpos and qvel (N, n), u (N, n-1), "
                              "revolutions (N,), and u_cmd where actuator limits bind) and "
                              ".sections (k, t, qpos, qvel, u, step_norm, active, saturated and "
                              "the law's own columns, as sections.csv).\n") +
                      kRaises);
}

std::string Docs::design() const {
  return fmt::format(
      "design the scenario's controller without running it: its design as arrays\n\n"
      "Arguments:\n"
      "  {:<13} {}\n  {:<13} {}; {}\n  {:<13} {}\n\n"
      "Returns a dict: controller (its name) and the keys its summary reports (summary.json's "
      "controller_summary) before a first step, lists of numbers as numpy arrays and spectra as "
      "complex arrays: the delayed-feedback design's orbit, section coordinates, Poincare-map "
      "Jacobians (section_A, section_B), design system (A, B, projection), K, compensator and "
      "closed-loop spectrum; the upright law's targets, gains and poles (docs/python.md lists "
      "each key).\n{}",
      "scenario", run_doc()["scenario"], "set", run_doc()["set"], kSet, "progress", kProgress,
      kRaises);
}

std::string Docs::shoot() const {
  return describe(shoot_doc(),
                  {{"model", "model", ""},
                   {"qd1", "qd1", ""},
                   {"guess", "guess", "a sequence"},
                   {"tol", "tol", ""}},
                  "a dict: x0 (numpy, the orbit's state at the handstand), period, residual, "
                  "boundary_residual, iterations.");
}

std::string Docs::linearize() const {
  return describe(linearize_doc(),
                  {{"model", "model", ""},
                   {"state", "state", "a sequence"},
                   {"tau", "tau", ""},
                   {"threads", "threads", ""},
                   {"full", "full", ""},
                   {"input_step", "input_step", ""},
                   {"variational", "variational", ""}},
                  "a dict: A, B (numpy), eigenvalues (complex numpy, largest modulus first), "
                  "coordinates, input_steps, return_time, tau (and A_variational, "
                  "relative_difference).");
}

std::string Docs::lyapunov() const {
  return describe(lyapunov_doc(),
                  {{"model", "model", ""},
                   {"state", "state", "a sequence"},
                   {"duration", "duration", ""},
                   {"transient", "transient", ""},
                   {"history_every", "history_every", ""}},
                  "a dict: spectrum (numpy, per second, largest first), sum, elapsed, status, "
                  "history_t and history (the estimate over time, every history_every seconds).");
}

std::string Docs::genmodel() const {
  return describe(genmodel_doc(),
                  {{"links", "links", "a list of (m, I, l, a)"},
                   {"convention", "convention", ""},
                   {"path", "out", "None: write no file"},
                   {"name", "name", ""},
                   {"gravity", "gravity", ""},
                   {"source", "source", ""}},
                  "the MJCF text (written to path when given).");
}

std::string Docs::sweep() const {
  return describe(sweep_doc(),
                  {{"scenario", "scenario", ""},
                   {"vary", "vary", "a dict {name: (lo, hi, n)}, or {name: (lo, hi)} with samples"},
                   {"samples", "samples", ""},
                   {"seed", "seed", ""},
                   {"threads", "threads", ""},
                   {"duration", "duration", ""},
                   {"set", "set", kSet},
                   {"progress", "", kProgress}},
                  "a dict of numpy arrays, one per column of the command line's CSV: index, "
                  "each varied quantity, status, converged, time_to_converge, max_abs_u, "
                  "singular, message.");
}

std::string Docs::render() const {
  return describe(render_doc(),
                  {{"scenario", "scenario", ""},
                   {"out", "out", ""},
                   {"duration", "duration", ""},
                   {"start", "from", ""},
                   {"fps", "fps", ""},
                   {"size", "size", "a pair (width, height)"},
                   {"set", "set", kSet},
                   {"snapshot", "snapshot", ""},
                   {"snapshot_time", "snapshot_time", ""},
                   {"scene", "scene", ""},
                   {"trail", "trail", ""},
                   {"speed", "speed", ""},
                   {"compare", "compare", ""},
                   {"compare_set", "compare_set", kSet},
                   {"plots", "plots", "a string"},
                   {"style", "style", ""},
                   {"stick_instants", "stick_instants", ""},
                   {"stick_every", "stick_every", ""},
                   {"controller", "", kController + std::string(" (the run on the left)")},
                   {"progress", "", kProgress}},
                  std::string("the dict gymsim render prints.\n") + kRaises);
}

std::string Docs::stick() const {
  return describe(stick_doc(),
                  {{"scenario", "scenario", ""},
                   {"out", "out", ""},
                   {"duration", "duration", ""},
                   {"instants", "instants", ""},
                   {"size", "size", "a pair (width, height)"},
                   {"set", "set", kSet},
                   {"controller", "", kController},
                   {"progress", "", kProgress}},
                  std::string("the dict gymsim stick prints.\n") + kRaises);
}

}  // namespace gymsim::python
