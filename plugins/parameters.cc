#include "plugins/parameters.h"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

#include "plugins/text.h"

namespace gymsim {

const std::vector<ParameterSpec>& parameter_specs() {
  using K = ParameterSpec::Kind;
  constexpr double inf = std::numeric_limits<double>::infinity();
  static const std::vector<ParameterSpec> specs = {
      {"controller",
       K::text,
       "",
       "control law run on the robot",
       {},
       "none",
       1,
       -inf,
       inf,
       false,
       {"none", "ddfc"}},
      {"initial.qpos",
       K::vector,
       "rad",
       "initial joint angles (keyframe 'initial')",
       {},
       "",
       0,
       -inf,
       inf,
       false,
       {}},
      {"initial.qvel",
       K::vector,
       "rad/s",
       "initial joint velocities (keyframe 'initial')",
       {},
       "",
       0,
       -inf,
       inf,
       false,
       {}},
      {"section.joint",
       K::number,
       "",
       "joint whose angle defines the Poincare section (0: q1)",
       {0},
       "",
       1,
       0,
       inf,
       true,
       {}},
      {"section.level",
       K::number,
       "rad",
       "section angle, mod 2 pi (default: the handstand, -pi gymnast / 0 chain)",
       {},
       "",
       1,
       -inf,
       inf,
       false,
       {}},
      {"section.direction",
       K::number,
       "",
       "+1: crossed while increasing, -1: while decreasing",
       {1},
       "",
       1,
       -1,
       1,
       true,
       {}},
      {"run.duration", K::number, "s", "simulated time", {10}, "", 1, 0, 1e7, false, {}},
      {"run.log_dt",
       K::number,
       "s",
       "trajectory.csv sample interval (0: every step)",
       {0.005},
       "",
       1,
       0,
       inf,
       false,
       {}},
      {"run.converge_tol",
       K::number,
       "",
       "step_norm below which a run counts as converged",
       {1e-6},
       "",
       1,
       0,
       inf,
       false,
       {}},
      // DDFC (paper 1, sec. 4.2.2; plugins/ddfc_controller.h)
      {"ddfc.design",
       K::text,
       "",
       "paper (eq. 27, 37 as printed), projected (family mode split off) or auto",
       {},
       "projected",
       1,
       -inf,
       inf,
       false,
       {"paper", "projected", "auto"}},
      {"ddfc.gains",
       K::text,
       "",
       "projected design: poles (ddfc.poles) or lqr",
       {},
       "poles",
       1,
       -inf,
       inf,
       false,
       {"poles", "lqr"}},
      {"ddfc.mu",
       K::number,
       "",
       "sign of the delayed difference y = mu (x(k) - x(k-1)) (eq. 24)",
       {1},
       "",
       1,
       -1,
       1,
       true,
       {}},
      {"ddfc.epsilon",
       K::number,
       "",
       "capture radius: the law acts only while |y| < epsilon",
       {1},
       "",
       1,
       0,
       inf,
       false,
       {}},
      {"ddfc.tau",
       K::number,
       "s",
       "control period: each pulse lasts tau after its crossing (eq. 23)",
       {0.005},
       "",
       1,
       1e-6,
       1,
       false,
       {}},
      {"ddfc.poles",
       K::vector,
       "",
       "closed-loop poles as re,im pairs",
       {},
       "",
       0,
       -inf,
       inf,
       false,
       {}},
      {"ddfc.lqr_q", K::number, "", "LQR state weight (Q = q I)", {1}, "", 1, 0, inf, false, {}},
      {"ddfc.lqr_r",
       K::number,
       "",
       "LQR input weight (R = r I) [1/(N m)^2]",
       {1e-6},
       "",
       1,
       1e-300,
       inf,
       false,
       {}},
      {"ddfc.orbit_qd1",
       K::number,
       "rad/s",
       "qd1 of the design orbit at the handstand (default: the initial qd1)",
       {},
       "",
       1,
       -inf,
       inf,
       false,
       {}},
      {"ddfc.orbit_guess",
       K::vector,
       "rad/s",
       "shooting start for qd2..qdn (default: grid search)",
       {},
       "",
       0,
       -inf,
       inf,
       false,
       {}},
      {"ddfc.u_max",
       K::number,
       "N m",
       "input limit per joint (0: none)",
       {0},
       "",
       1,
       0,
       inf,
       false,
       {}},
      {"ddfc.force",
       K::number,
       "",
       "1: run a design whose closed loop is not Schur",
       {0},
       "",
       1,
       0,
       1,
       true,
       {}},
  };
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
