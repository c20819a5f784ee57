#include "plugins/parameters.h"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

#include "plugins/text.h"

namespace gymsim {

namespace {

using Kind = ParameterSpec::Kind;
constexpr double kInf = std::numeric_limits<double>::infinity();

// table rows: a number (with default, range), a vector, a choice of text
ParameterSpec number(const char* name, const char* units, std::vector<double> value, double lo,
                     double hi, const char* doc, bool integer = false) {
  return {name, Kind::number, units, doc, std::move(value), "", 1, lo, hi, integer, {}};
}
ParameterSpec vector(const char* name, const char* units, const char* doc) {
  return {name, Kind::vector, units, doc, {}, "", 0, -kInf, kInf, false, {}};
}
ParameterSpec vector(const char* name, const char* units, std::vector<double> value, int length,
                     const char* doc) {
  return {name, Kind::vector, units, doc, std::move(value), "", length, -kInf, kInf, false, {}};
}
ParameterSpec text(const char* name, const char* value, std::vector<std::string> choices,
                   const char* doc) {
  return {name, Kind::text, "", doc, {}, value, 1, -kInf, kInf, false, std::move(choices)};
}

}  // namespace

const std::vector<ParameterSpec>& parameter_specs() {
  // clang-format off
  static const std::vector<ParameterSpec> specs = {
      text("controller", "none", {"none", "ddfc", "composite"}, "control law run on the robot"),
      vector("initial.qpos", "rad", "initial joint angles (keyframe 'initial'; length nq)"),
      vector("initial.qvel", "rad/s", "initial joint velocities (keyframe 'initial'; length nv)"),
      number("section.joint", "", {0}, 0, kInf, "joint whose angle defines the Poincare section (0: q1)", true),
      number("section.level", "rad", {}, -kInf, kInf, "section angle mod 2 pi (default: the handstand, -pi gymnast, 0 chain)"),
      number("section.direction", "", {1}, -1, 1, "+1: crossed while increasing, -1: while decreasing", true),
      number("run.duration", "s", {10}, 0, 1e7, "simulated time"),
      number("run.log_dt", "s", {0.005}, 0, kInf, "trajectory.csv sample interval (0: every step)"),
      number("run.converge_tol", "", {1e-6}, 0, kInf, "step_norm below which a run counts as converged"),
      // DDFC (paper 1, sec. 4.2.2; plugins/ddfc_controller.h)
      text("ddfc.design", "projected", {"paper", "projected", "auto"}, "paper (eq. 27, 37 as printed), projected (family mode split off) or auto"),
      text("ddfc.gains", "poles", {"poles", "radial", "lqr"}, "projected design: poles (ddfc.poles), radial (ddfc.radius) or lqr"),
      number("ddfc.mu", "", {1}, -1, 1, "sign of the delayed difference y = mu (x(k) - x(k-1)) (eq. 24)", true),
      number("ddfc.epsilon", "rad, rad/s", {1}, 0, kInf, "capture radius: the law acts only while |x(k) - x(k-1)| < epsilon"),
      number("ddfc.tau", "s", {0.005}, 1e-6, 1, "control period: each pulse lasts tau after its crossing (eq. 23)"),
      vector("ddfc.poles", "", "closed-loop poles as re,im pairs"),
      number("ddfc.radius", "", {0.8}, 0, 1, "radial gains: the modulus the open-loop multipliers are moved to"),
      number("ddfc.lqr_q", "", {1}, 0, kInf, "LQR state weight (Q = q I)"),
      number("ddfc.lqr_r", "1/(N m)^2", {1e-6}, 1e-300, kInf, "LQR input weight (R = r I)"),
      number("ddfc.orbit_qd1", "rad/s", {}, -kInf, kInf, "qd1 of the design orbit at the handstand (default: the initial qd1)"),
      vector("ddfc.orbit_guess", "rad/s", "shooting start for qd2..qdn (default: grid search)"),
      number("ddfc.u_max", "N m", {0}, 0, kInf, "input limit per joint (0: none)"),
      number("ddfc.force", "", {0}, 0, 1, "1: run a design whose closed loop is not Schur", true),
      // composite control (paper 2, eq. 33 and Theorem 2; plugins/composite_controller.h)
      number("composite.theta", "", {3}, 1e-6, 1e6, "Theta of eq. (33): time-scale factor of the fast sigma loop"),
      vector("composite.k", "N m/s^2, 1/s^3, 1/s^2, 1/s", {200, 6, 12, 8}, 4, "K1..K4 of eq. (33): K1 > 0, s^3 + K4 s^2 + K3 s + K2 Hurwitz"),
      number("composite.center_joint", "", {1}, 1, kInf, "index of the joint carrying w, 1..n-1 (1: q2)", true),
      vector("composite.k_slow", "1/s^2, 1/s", {1, 2}, 0, "K_i1, K_i2 of v_i = -K_i1 (q_i - q_i*) - K_i2 qd_i for the other joints (2 values, or 2 per joint)"),
      number("composite.u_max", "N m", {0}, 0, kInf, "torque limit per joint (0: none)"),
      number("composite.singular_tol", "", {1e-2}, 0, 0.999, "|h_c| / (g M reach) below which the state counts as singular"),
      text("composite.on_singular", "stop", {"stop", "saturate"}, "at a singular point: stop the run, or bound h_c and the torques and go on"),
      vector("composite.targets", "rad", "target postures q2..qn, flattened (q1 of each: centre of mass over the pivot; default: straight up)"),
      number("composite.hold", "s", {30}, 1e-3, kInf, "seconds each target is held before the next (composite.targets)"),
  };
  // clang-format on
  return specs;
}

const ParameterSpec& parameter_spec(const std::string& name) {
  for (const ParameterSpec& s : parameter_specs()) {
    if (s.name == name) return s;
  }
  std::string known;
  for (const ParameterSpec& s : parameter_specs()) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown parameter '" + name + "' (known: " + known + ")");
}

void Parameters::check(const ParameterSpec& spec, const std::vector<double>& v) const {
  const int want = spec.kind == ParameterSpec::Kind::number ? 1
                   : spec.length > 0                        ? spec.length
                   : lengths_.count(spec.name)              ? lengths_.at(spec.name)
                                                            : -1;
  if (want >= 0 && static_cast<int>(v.size()) != want) {
    throw std::invalid_argument(
        fmt::format("parameter {} needs {} value(s), got {}", spec.name, want, v.size()));
  }
  for (double x : v) {
    if (!std::isfinite(x))
      throw std::invalid_argument("parameter " + spec.name + " must be finite");
    if (x < spec.lo || x > spec.hi) {
      throw std::invalid_argument(
          fmt::format("parameter {} = {} is outside [{}, {}]", spec.name, x, spec.lo, spec.hi));
    }
    if (spec.integer && x != std::round(x)) {
      throw std::invalid_argument(
          fmt::format("parameter {} = {} must be a whole number", spec.name, x));
    }
  }
}

void Parameters::set(const std::string& name, const std::string& value) {
  // "group.name.i": one component of a vector
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos && dot + 1 < name.size() &&
      name.find_first_not_of("0123456789", dot + 1) == std::string::npos) {
    const std::string base = name.substr(0, dot);
    const ParameterSpec& spec = parameter_spec(base);
    if (spec.kind != ParameterSpec::Kind::vector)
      throw std::invalid_argument("parameter " + base + " is not a vector");
    if (!numbers_.count(base))
      throw std::invalid_argument("parameter " + base + " has no value to change a component of");
    std::vector<double> v = numbers_.at(base);
    const size_t i = std::stoul(name.substr(dot + 1));
    if (i >= v.size())
      throw std::invalid_argument(
          fmt::format("{}: component {} is out of range (size {})", base, i, v.size()));
    v[i] = parse_number(value);
    set_vector(base, v);
    return;
  }
  const ParameterSpec& spec = parameter_spec(name);
  if (spec.kind == ParameterSpec::Kind::text) {
    const std::string t = trim(value);
    if (!spec.choices.empty() &&
        std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end()) {
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      throw std::invalid_argument("parameter " + name + " = '" + t + "' is not one of: " + list);
    }
    texts_[name] = t;
    return;
  }
  try {
    set_vector(name, parse_numbers(value));
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("parameter ", 0) == 0) throw;
    throw std::invalid_argument("parameter " + name + ": " + what);
  }
}

void Parameters::set_vector(const std::string& name, const std::vector<double>& value) {
  const ParameterSpec& spec = parameter_spec(name);
  if (spec.kind == ParameterSpec::Kind::text)
    throw std::invalid_argument("parameter " + name + " is text");
  check(spec, value);
  numbers_[name] = value;
}

void Parameters::set_length(const std::string& name, int length) {
  lengths_[name] = length;
  if (numbers_.count(name)) check(parameter_spec(name), numbers_.at(name));
}

bool Parameters::is_set(const std::string& name) const {
  return numbers_.count(name) || texts_.count(name);
}

const std::vector<double>& Parameters::vector(const std::string& name) const {
  const ParameterSpec& spec = parameter_spec(name);
  auto it = numbers_.find(name);
  if (it != numbers_.end()) return it->second;
  if (spec.default_value.empty())
    throw std::invalid_argument("parameter " + name + " has no value");
  return spec.default_value;
}

double Parameters::number(const std::string& name) const { return vector(name).at(0); }

int Parameters::integer(const std::string& name) const {
  return static_cast<int>(std::lround(number(name)));
}

const std::string& Parameters::text(const std::string& name) const {
  auto it = texts_.find(name);
  return it != texts_.end() ? it->second : parameter_spec(name).default_text;
}

nlohmann::json Parameters::effective() const {
  nlohmann::json j = nlohmann::json::object();
  for (const ParameterSpec& s : parameter_specs()) {
    if (s.kind == ParameterSpec::Kind::text) {
      j[s.name] = text(s.name);
    } else if (numbers_.count(s.name) || !s.default_value.empty()) {
      const auto& v = vector(s.name);
      if (s.kind == ParameterSpec::Kind::number) {
        j[s.name] = v[0];
      } else {
        j[s.name] = v;
      }
    }
  }
  return j;
}

}  // namespace gymsim
