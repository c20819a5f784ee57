#include "plugins/base/parameters.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controllers/field_error.h"
#include "plugins/base/text.h"

namespace gymsim {
namespace {

const std::string kBody = "<body>";

// "group.name.i": `base` "group.name" and `index` "i"; false for a name of another form
bool split_component(const std::string& name, std::string& base, std::string& index) {
  const auto dot = name.find_last_of('.');
  if (dot == std::string::npos || dot + 1 >= name.size() ||
      name.find_first_not_of("0123456789", dot + 1) != std::string::npos)
    return false;
  base = name.substr(0, dot);
  index = name.substr(dot + 1);
  return true;
}

}  // namespace

std::string pattern_body(const ParameterSpec& pattern, const std::string& name) {
  const auto at = pattern.name.find(kBody);
  if (at == std::string::npos) return "";
  const std::string prefix = pattern.name.substr(0, at);
  const std::string suffix = pattern.name.substr(at + kBody.size());
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return "";
  return name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
}

const ParameterSpec& ParameterTable::find(const std::string& name) const {
  for (const ParameterSpec& s : specs) {
    if (s.name == name) return s;
  }
  for (const ParameterSpec& s : patterns) {
    if (!pattern_body(s, name).empty()) return s;
  }
  std::string known;
  for (const ParameterSpec& s : specs) known += (known.empty() ? "" : ", ") + s.name;
  for (const ParameterSpec& s : patterns) known += ", " + s.name;
  throw FieldError(name, "is unknown (known: " + known + ")");
}

namespace {

// the Levenshtein distance of a and b
size_t edits(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

std::string namespace_of(const std::string& name) { return name.substr(0, name.find('.')); }

}  // namespace

bool ParameterTable::is_own(const std::string& name) const {
  const bool dotted = name.find('.') != std::string::npos;
  for (const auto* list : {&specs, &patterns}) {
    for (const ParameterSpec& s : *list) {
      const bool spec_dotted = s.name.find('.') != std::string::npos;
      if (s.name == name) return true;
      if (dotted && spec_dotted && namespace_of(s.name) == namespace_of(name)) return true;
      if (!dotted && !spec_dotted && edits(s.name, name) <= 2) return true;
    }
  }
  return false;
}

Parameters::Parameters(const ParameterTable& table) : table_(&table) {}

const ParameterSpec& Parameters::spec(const std::string& name) const {
  const ParameterSpec& s = table_->find(name);
  const std::string body = pattern_body(s, name);
  if (body.empty() || pattern_defaults_.count(name)) return s;
  const std::string bodies = fmt::format("bodies: {}", fmt::join(bodies_, ", "));
  if (body == world_) {
    throw FieldError(name, fmt::format(": '{}' is the world body, fixed in space; name a moving "
                                       "body ({})",
                                       body, bodies));
  }
  throw FieldError(name, fmt::format(": no body named '{}' ({})", body, bodies));
}

int Parameters::length_of(const ParameterSpec& spec) const {
  using Length = ParameterSpec::Length;
  if (spec.kind == ParameterSpec::Kind::number) return 1;
  switch (spec.sized) {
    case Length::fixed:
      return spec.length;
    case Length::any:
      return -1;
    case Length::nq:
      return nq_;
    case Length::nv:
      return nv_;
    case Length::actuated:
      return actuated_;
  }
  return -1;
}

void Parameters::check(const ParameterSpec& spec, const std::vector<double>& v,
                       const std::string& label) const {
  const int want = length_of(spec);
  if (want >= 0 && static_cast<int>(v.size()) != want)
    throw FieldError(label, fmt::format("needs {} value(s), got {}", want, v.size()));
  // a vector's value is named by its component: initial.qvel.0
  const bool vector = spec.kind != ParameterSpec::Kind::number && v.size() > 1;
  for (size_t i = 0; i < v.size(); ++i)
    check_value(spec, v[i], vector ? label + "." + std::to_string(i) : label);
}

void Parameters::check_value(const ParameterSpec& spec, double x, const std::string& label) const {
  for (const auto& [word, value] : spec.words) {
    if (x == value) return;  // a word's value, given as the word or the number
  }
  if (!std::isfinite(x)) throw FieldError(label, "must be finite");
  // a whole number's value and bounds in full (4294967297, not 4.29497e+09)
  const auto shown = [&](double v) {
    return spec.integer && std::abs(v) < 1e17 ? fmt::format("{:.0f}", v) : fmt::format("{:g}", v);
  };
  if (x < spec.lo || x > spec.hi || (spec.lo_open && x == spec.lo))
    throw FieldError(label, fmt::format("= {} is outside {}{}, {}]", shown(x),
                                        spec.lo_open ? "(" : "[", shown(spec.lo), shown(spec.hi)));
  if (spec.integer && x != std::round(x))
    throw FieldError(label, fmt::format("= {} must be a whole number", x));
}

void Parameters::set(const std::string& name, const std::string& value) {
  std::string base, index;
  if (split_component(name, base, index)) {
    spec(base);  // an unknown name before a bad value
    double x = 0;
    try {
      x = parse_number(value);
    } catch (const std::invalid_argument& e) {
      throw FieldError(name, std::string(": ") + e.what());
    }
    set_component(base, index, x);
    return;
  }
  const ParameterSpec& spec = this->spec(name);
  if (spec.kind == ParameterSpec::Kind::text) {
    const std::string t = trim(value);
    if (!spec.choices.empty() &&
        std::find(spec.choices.begin(), spec.choices.end(), t) == spec.choices.end()) {
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      throw FieldError(name, "= '" + t + "' is not one of: " + list);
    }
    texts_[name] = t;
    return;
  }
  for (const auto& [word, number] : spec.words) {
    if (trim(value) == word) return set_vector(name, {number});
  }
  std::vector<double> v;
  try {
    v = parse_numbers(value);
  } catch (const std::invalid_argument& e) {
    throw FieldError(name, std::string(": ") + e.what());
  }
  set_vector(name, v);
}

void Parameters::set_component(const std::string& base, const std::string& index, double value) {
  const std::string name = base + "." + index;
  const ParameterSpec& spec = this->spec(base);
  if (spec.kind != ParameterSpec::Kind::vector) throw FieldError(base, "is not a vector");
  const auto set = numbers_.find(base);
  const auto given = pattern_defaults_.find(base);
  if (set == numbers_.end() && given == pattern_defaults_.end())
    throw FieldError(base, "has no value to change a component of");
  std::vector<double> v = set != numbers_.end() ? set->second : given->second;
  const size_t i = index.size() > 9 ? v.size() : std::stoul(index);
  if (i >= v.size())
    throw FieldError(base,
                     fmt::format(": component {} is out of range (size {})", index, v.size()));
  v[i] = value;
  check_value(spec, v[i], name);  // the component, named as given
  numbers_[base] = v;
}

void Parameters::set_vector(const std::string& name, const std::vector<double>& value) {
  std::string base, index;
  if (value.size() == 1 && split_component(name, base, index)) {
    set_component(base, index, value[0]);  // a <numeric> entry "group.name.i"
    return;
  }
  const ParameterSpec& spec = this->spec(name);
  if (spec.kind == ParameterSpec::Kind::text) throw FieldError(name, "is text, not a number");
  check(spec, value, name);
  numbers_[name] = value;
}

void Parameters::set_sizes(int nq, int nv, int actuated) {
  nq_ = nq, nv_ = nv, actuated_ = actuated;
  for (const auto& [name, v] : numbers_) check(spec(name), v, name);
}

void Parameters::set_bodies(const std::string& world, const std::vector<std::string>& bodies,
                            std::map<std::string, std::vector<double>> defaults) {
  world_ = world;
  bodies_ = bodies;
  pattern_defaults_ = std::move(defaults);
}

bool Parameters::is_set(const std::string& name) const {
  return numbers_.count(name) || texts_.count(name);
}

const std::vector<double>& Parameters::vector(const std::string& name) const {
  const ParameterSpec& spec = this->spec(name);
  auto it = numbers_.find(name);
  if (it != numbers_.end()) return it->second;
  auto given = pattern_defaults_.find(name);
  if (given != pattern_defaults_.end()) return given->second;
  if (spec.default_value.empty()) throw FieldError(name, "has no value");
  return spec.default_value;
}

double Parameters::number(const std::string& name) const { return vector(name).at(0); }

int Parameters::integer(const std::string& name) const {
  return static_cast<int>(std::lround(number(name)));
}

const std::string& Parameters::text(const std::string& name) const {
  auto it = texts_.find(name);
  return it != texts_.end() ? it->second : spec(name).default_text;
}

std::map<std::string, std::vector<double>> Parameters::pattern_values() const {
  std::map<std::string, std::vector<double>> values;
  for (const auto& [name, v] : numbers_) {
    if (pattern_defaults_.count(name)) values[name] = v;
  }
  return values;
}

nlohmann::json Parameters::effective() const {
  nlohmann::json j = nlohmann::json::object();
  for (const ParameterSpec& s : table_->specs) {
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
  for (const auto& [name, v] : pattern_values()) {
    if (table_->find(name).kind == ParameterSpec::Kind::number) {
      j[name] = v[0];
    } else {
      j[name] = v;
    }
  }
  return j;
}

}  // namespace gymsim
