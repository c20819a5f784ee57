#include "plugins/scenario/parameter_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <stdexcept>

#include "plugins/base/parameter_binding.h"
#include "plugins/control/registry.h"

namespace gymsim {
namespace {

using namespace binding;
using Kind = ParameterSpec::Kind;
using Length = ParameterSpec::Length;
constexpr double kInf = std::numeric_limits<double>::infinity();
// beyond it MuJoCo calls a state diverged
constexpr double kMaxState = mjMAXVAL;

// `controller`: none, or the name of a registered module
ParameterSpec controller_spec() {
  ParameterSpec spec;
  spec.name = "controller";
  spec.kind = Kind::text;
  spec.doc = "control law run on the robot (none: free motion, zero input)";
  spec.default_text = "none";
  spec.choices = {"none"};
  for (const ControllerModule* m : controller_modules()) spec.choices.push_back(m->name);
  return spec;
}

// initial.qpos, initial.qvel: the keyframe `initial` of the scenario (scenario/scenario.cc)
std::vector<ParameterSpec> initial_state_specs() {
  const auto spec = [](const char* name, const char* units, Length sized, const char* default_doc,
                       const char* doc) {
    ParameterSpec s;
    s.name = name, s.kind = Kind::vector, s.units = units, s.sized = sized;
    s.default_doc = default_doc, s.doc = doc, s.lo = -kMaxState, s.hi = kMaxState;
    return s;
  };
  return {spec("initial.qpos", "rad", Length::nq, "keyframe `initial`",
               "initial joint angles (the model's reference pose without a keyframe)"),
          spec("initial.qvel", "rad/s", Length::nv, "keyframe `initial`",
               "initial joint velocities (zero without a keyframe)")};
}

// model.<body>.*: a body's inertial numbers, set on the model as loaded before anything else
// (scenario/model_parameters.h), each defaulting to the model's own value; the checks that a
// moving body's numbers must pass are made there, with the model
std::vector<ParameterSpec> model_patterns() {
  const auto pattern = [](const char* name, Kind kind, const char* units, int length,
                          const char* doc) {
    ParameterSpec s;
    s.name = name, s.kind = kind, s.units = units, s.length = length, s.doc = doc;
    s.default_doc = "the model's";
    return s;
  };
  return {
      pattern("model.<body>.mass", Kind::number, "kg", 1, "mass of the body (positive)"),
      pattern("model.<body>.com", Kind::vector, "m", 3, "centre of mass in the body frame"),
      pattern("model.<body>.inertia", Kind::vector, "kg m^2", 3,
              "principal moments of inertia about the centre of mass, on the model's principal "
              "axes (positive, I1 + I2 >= I3 in every order)"),
  };
}

// clang-format off
const Bindings<Section>& section_bindings() {
  static const Bindings<Section> b = {
      whole<Section>("section.joint", &Section::joint, 0, kInf, "joint whose angle defines the Poincare section (0: q1)"),
      derived<Section>("section.level", &Section::level, "rad", -1000, 1000, "the handstand", "section angle, reduced mod 2 pi to [-pi, pi) (the handstand: -pi gymnast, 0 chain)"),
      whole<Section>("section.direction", &Section::direction, -1, 1, "+1: crossed while increasing, -1: while decreasing"),
  };
  return b;
}

const Bindings<ClosedLoopSettings>& run_bindings() {
  using S = ClosedLoopSettings;
  static const Bindings<S> b = {
      number<S>("run.duration", &S::duration, "s", 0, 1e7, "simulated time"),
      number<S>("run.log_dt", &S::log_dt, "s", 0, kInf, "trajectory.csv sample interval (0: every step)"),
      number<S>("run.converge_tol", &S::converge_tol, "", 0, kInf, "step_norm below which a run counts as converged"),
  };
  return b;
}
// clang-format on

// one parameter's cells of the markdown table: default, units, range
std::string default_cell(const ParameterSpec& s) {
  if (!s.default_doc.empty()) return s.default_doc;
  if (s.kind == Kind::text) return s.default_text.empty() ? "" : "`" + s.default_text + "`";
  std::vector<std::string> v;
  for (double x : s.default_value) v.push_back(fmt::format("{:g}", x));
  return fmt::format("{}", fmt::join(v, ", "));
}

std::string range_cell(const ParameterSpec& s) {
  if (!s.choices.empty()) {
    std::vector<std::string> c;
    for (const std::string& x : s.choices) c.push_back("`" + x + "`");
    return fmt::format("{}", fmt::join(c, ", "));
  }
  if (s.kind == Kind::text) return "a file";
  const char* const sizes[] = {"", "any number of values", "nq values", "nv values",
                               "n - 1 values"};
  std::string size = s.kind == Kind::number ? "" : sizes[static_cast<int>(s.sized)];
  if (s.kind == Kind::vector && s.sized == Length::fixed) size = fmt::format("{} values", s.length);
  const auto bound = [&](double x) {
    if (std::isinf(x)) return std::string(x > 0 ? "inf" : "-inf");
    return s.integer ? fmt::format("{:.0f}", x) : fmt::format("{:g}", x);
  };
  std::string range;
  if (std::isfinite(s.lo) || std::isfinite(s.hi))
    range = fmt::format("{}{}{}, {}]", s.integer ? "whole, " : "", s.lo_open ? "(" : "[",
                        bound(s.lo), bound(s.hi));
  if (!size.empty() && !range.empty()) return size + ", each in " + range;
  return size + range;
}

}  // namespace

const ParameterTable& parameter_table() {
  static const ParameterTable table = [] {
    ParameterTable t;
    t.specs.push_back(controller_spec());
    for (const ParameterSpec& s : initial_state_specs()) t.specs.push_back(s);
    for (const ParameterSpec& s : specs_of(section_bindings())) t.specs.push_back(s);
    for (const ParameterSpec& s : specs_of(run_bindings())) t.specs.push_back(s);
    for (const ControllerModule* m : controller_modules()) {
      for (const ParameterSpec& s : m->parameters) t.specs.push_back(s);
    }
    t.patterns = model_patterns();
    return t;
  }();
  return table;
}

Section read_section(const Parameters& p, double top_angle, int n) {
  return with_parameter_names(section_bindings(), [&] {
    Section s;
    s.level = top_angle;
    s = read_all(section_bindings(), p, s);
    // one section, however it is written: the level reduced to [-pi, pi), so that -pi, pi and
    // 3 pi count the same revolutions; beyond a few hundred turns the reduction loses digits
    s.level -= 2 * M_PI * std::floor((s.level + M_PI) / (2 * M_PI));
    if (s.level >= M_PI) s.level -= 2 * M_PI;
    s.validate(n);
    return s;
  });
}

ClosedLoopSettings read_closed_loop(const Parameters& p) {
  return read_all(run_bindings(), p, ClosedLoopSettings{});
}

std::string parameter_table_markdown() {
  std::string md = "| name | default | units | range | meaning |\n|---|---|---|---|---|\n";
  const ParameterTable& t = parameter_table();
  std::vector<const ParameterSpec*> rows;
  for (const ParameterSpec& s : t.specs) rows.push_back(&s);
  // the patterns after the scenario's own, before the controllers'
  auto at = rows.begin() + 1 + static_cast<long>(initial_state_specs().size()) +
            static_cast<long>(section_bindings().size() + run_bindings().size());
  for (const ParameterSpec& s : t.patterns) at = rows.insert(at, &s) + 1;
  // a | inside a cell is written \| (|x(k) - x(k-1)|)
  const auto cell = [](std::string text) {
    for (size_t i = text.find('|'); i != std::string::npos; i = text.find('|', i + 2))
      text.insert(i, "\\");
    return text;
  };
  for (const ParameterSpec* s : rows) {
    md += fmt::format("| `{}` | {} | {} | {} | {} |\n", s->name, cell(default_cell(*s)),
                      cell(s->units), cell(range_cell(*s)), cell(s->doc));
  }
  return md;
}

}  // namespace gymsim
