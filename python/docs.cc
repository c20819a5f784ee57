#include "python/docs.h"

#include <fmt/format.h>

#include "tools/commands.h"

namespace gymsim::python {

Docs::Docs() {
  for (auto add : {tools::add_run, tools::add_shoot, tools::add_genmodel, tools::add_linearize,
                   tools::add_lyapunov, tools::add_sweep, tools::add_render, tools::add_stick})
    add(app_);
}

std::string Docs::describe(const std::string& command, const std::vector<Argument>& arguments,
                           const std::string& returns) const {
  const CLI::App* sub = app_.get_subcommand(command);
  std::string doc = sub->get_description() + " (gymsim " + command + ")\n\nArguments:\n";
  for (const Argument& a : arguments) {
    std::string text;
    if (!a.option.empty()) text = sub->get_option(a.option)->get_description();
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
  return describe("run",
                  {{"scenario", "scenario", ""},
                   {"duration", "--duration", ""},
                   {"set", "--set", kSet},
                   {"controller", "", kController},
                   {"progress", "", kProgress}},
                  std::string("an object with .summary (the dict of summary.json), .trajectory "
                              "(numpy arrays t (N,), qpos and qvel (N, n), u (N, n-1), "
                              "revolutions (N,), and u_cmd where actuator limits bind) and "
                              ".sections (k, t, qpos, qvel, u, step_norm, active, saturated and "
                              "the law's own columns, as sections.csv).\n") +
                      kRaises);
}

std::string Docs::shoot() const {
  return describe("shoot",
                  {{"model", "model", ""},
                   {"qd1", "--qd1", ""},
                   {"guess", "--guess", "a sequence"},
                   {"tol", "--tol", ""}},
                  "a dict: x0 (numpy, the orbit's state at the handstand), period, residual, "
                  "boundary_residual, iterations.");
}

std::string Docs::linearize() const {
  return describe("linearize",
                  {{"model", "model", ""},
                   {"state", "--state", "a sequence"},
                   {"tau", "--tau", ""},
                   {"threads", "--threads", ""},
                   {"full", "--full", ""},
                   {"input_step", "--input-step", ""},
                   {"variational", "--variational", ""}},
                  "a dict: A, B (numpy), eigenvalues (complex numpy, largest modulus first), "
                  "coordinates, input_steps, return_time, tau (and A_variational, "
                  "relative_difference).");
}

std::string Docs::lyapunov() const {
  return describe("lyapunov",
                  {{"model", "model", ""},
                   {"state", "--state", "a sequence"},
                   {"duration", "--duration", ""},
                   {"transient", "--transient", ""},
                   {"history_every", "", "seconds between rows of the convergence history"}},
                  "a dict: spectrum (numpy, per second, largest first), sum, elapsed, status, "
                  "history_t and history (the estimate over time, as --history writes it).");
}

std::string Docs::genmodel() const {
  return describe("genmodel",
                  {{"links", "--links", "a list of (m, I, l, a)"},
                   {"convention", "--convention", ""},
                   {"path", "--output", "None: write no file"},
                   {"name", "--name", ""},
                   {"gravity", "--gravity", ""},
                   {"source", "--source", ""}},
                  "the MJCF text (written to path when given).");
}

std::string Docs::sweep() const {
  return describe(
      "sweep",
      {{"scenario", "scenario", ""},
       {"vary", "--vary", "a dict {name: (lo, hi, n)}, or {name: (lo, hi)} with samples"},
       {"samples", "--samples", ""},
       {"seed", "--seed", ""},
       {"threads", "--threads", ""},
       {"duration", "--duration", ""},
       {"set", "--set", kSet},
       {"progress", "", kProgress}},
      "a dict of numpy arrays, one per column of the command line's CSV: index, "
      "each varied quantity, status, converged, time_to_converge, max_abs_u, "
      "singular, message.");
}

std::string Docs::render() const {
  return describe("render",
                  {{"scenario", "scenario", ""},
                   {"out", "--out", ""},
                   {"duration", "--duration", ""},
                   {"start", "--from", ""},
                   {"fps", "--fps", ""},
                   {"size", "--size", "a pair (width, height)"},
                   {"set", "--set", kSet},
                   {"snapshot", "--snapshot", ""},
                   {"snapshot_time", "--snapshot-time", ""},
                   {"scene", "--scene", ""},
                   {"trail", "--trail", ""},
                   {"speed", "--speed", ""},
                   {"compare", "--compare", ""},
                   {"compare_set", "--compare-set", kSet},
                   {"plots", "--plots", "a string"},
                   {"style", "--style", ""},
                   {"stick_instants", "--stick-instants", ""},
                   {"stick_every", "--stick-every", ""},
                   {"controller", "", kController + std::string(" (the run on the left)")},
                   {"progress", "", kProgress}},
                  std::string("the dict gymsim render prints.\n") + kRaises);
}

std::string Docs::stick() const {
  return describe("stick",
                  {{"scenario", "scenario", ""},
                   {"out", "--out", ""},
                   {"duration", "--duration", ""},
                   {"instants", "--instants", ""},
                   {"size", "--size", "a pair (width, height)"},
                   {"set", "--set", kSet},
                   {"controller", "", kController},
                   {"progress", "", kProgress}},
                  std::string("the dict gymsim stick prints.\n") + kRaises);
}

}  // namespace gymsim::python
