#include "plugins/scenario/parameters.h"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>

#include "plugins/base/text.h"

namespace gymsim {

const ParameterSpec& parameter_spec(const std::string& name) {
  for (const ParameterSpec& s : parameter_specs()) {
    if (s.name == name) return s;
  }
  std::string known;
  for (const ParameterSpec& s : parameter_specs()) known += (known.empty() ? "" : ", ") + s.name;
  throw std::invalid_argument("unknown parameter '" + name + "' (known: " + known + ")");
}

void Parameters::check(const ParameterSpec& spec, const std::vector<double>& v,
                       const std::string& label) const {
  const int want = spec.kind == ParameterSpec::Kind::number ? 1
                   : spec.length > 0                        ? spec.length
                   : lengths_.count(spec.name)              ? lengths_.at(spec.name)
                                                            : -1;
  if (want >= 0 && static_cast<int>(v.size()) != want) {
    throw std::invalid_argument(
        fmt::format("parameter {} needs {} value(s), got {}", label, want, v.size()));
  }
  // a vector's value is named by its component: initial.qvel.0
  const bool vector = spec.kind != ParameterSpec::Kind::number && v.size() > 1;
  for (size_t i = 0; i < v.size(); ++i)
    check_value(spec, v[i], vector ? label + "." + std::to_string(i) : label);
}

void Parameters::check_value(const ParameterSpec& spec, double x, const std::string& label) const {
  if (!std::isfinite(x)) throw std::invalid_argument("parameter " + label + " must be finite");
  if (x < spec.lo || x > spec.hi) {
    throw std::invalid_argument(
        fmt::format("parameter {} = {:g} is outside [{:g}, {:g}]", label, x, spec.lo, spec.hi));
  }
  if (spec.integer && x != std::round(x)) {
    throw std::invalid_argument(fmt::format("parameter {} = {} must be a whole number", label, x));
  }
}

void Parameters::set(const std::string& name, const std::string& value) {
  // "group.name.i": one component of a vector
  const auto dot = name.find_last_of('.');
  if (dot != std::string::npos && dot + 1 < name.size() &&
      name.find_first_not_of("0123456789", dot + 1) == std::string::npos) {
    set_component(name.substr(0, dot), name.substr(dot + 1), value);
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
  std::vector<double> v;
  try {
    v = parse_numbers(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameter " + name + ": " + e.what());
  }
  set_vector(name, v);
}

void Parameters::set_component(const std::string& base, const std::string& index,
                               const std::string& value) {
  const std::string name = base + "." + index;
  const ParameterSpec& spec = parameter_spec(base);
  if (spec.kind != ParameterSpec::Kind::vector)
    throw std::invalid_argument("parameter " + base + " is not a vector");
  if (!numbers_.count(base))
    throw std::invalid_argument("parameter " + base + " has no value to change a component of");
  std::vector<double> v = numbers_.at(base);
  const size_t i = index.size() > 9 ? v.size() : std::stoul(index);
  if (i >= v.size())
    throw std::invalid_argument(
        fmt::format("{}: component {} is out of range (size {})", base, index, v.size()));
  try {
    v[i] = parse_number(value);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("parameter " + name + ": " + e.what());
  }
  check_value(spec, v[i], name);  // the component, named as given
  numbers_[base] = v;
}

void Parameters::set_vector(const std::string& name, const std::vector<double>& value) {
  const ParameterSpec& spec = parameter_spec(name);
  if (spec.kind == ParameterSpec::Kind::text)
    throw std::invalid_argument("parameter " + name + " is text");
  check(spec, value, name);
  numbers_[name] = value;
}

void Parameters::set_length(const std::string& name, int length) {
  lengths_[name] = length;
  if (numbers_.count(name)) check(parameter_spec(name), numbers_.at(name), name);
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
