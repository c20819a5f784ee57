// Named scenario parameters: `group.name` entries from an MJCF scenario's <custom> block and
// from overrides "name=value", checked against one table of specs (name, kind, length, range,
// default, units, meaning). The table is scenario/parameter_table.cc, whose defaults are those
// of the settings structs the parameters fill.
//
// An unknown name, a value of the wrong length, out of range or not finite is an error
// (std::invalid_argument) before any simulation starts.
//
// Besides the fixed names, a pattern names one parameter per body of the model:
// `model.<body>.mass` names model.link2.mass (scenario/model_parameters.h). Its default is the
// model's own value, and a body the model does not have is an error naming the parameter.
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace gymsim {

struct ParameterSpec {
  enum class Kind { number, vector, text };
  std::string name;
  Kind kind = Kind::number;
  std::string units;
  std::string doc;
  std::vector<double> default_value;  // number/vector; empty: derived from the model when unset
  std::string default_text;           // text
  int length = 1;                     // vector length; 0: set by the model (nq, nv, ...)
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool integer = false;
  std::vector<std::string> choices;  // text: the allowed values
};

// Every parameter gymsim knows, in one table (scenario/parameter_table.cc): the fixed names and
// the patterns, whose name holds `<body>` where a body's name goes.
const std::vector<ParameterSpec>& parameter_specs();
const std::vector<ParameterSpec>& parameter_patterns();
// the spec of a fixed name or the pattern a name has the form of; throws on an unknown name
const ParameterSpec& parameter_spec(const std::string& name);
// the body a name of the form of `pattern` names (model.link2.mass: link2), "" for another form
std::string pattern_body(const ParameterSpec& pattern, const std::string& name);

class Parameters {
 public:
  // Parses and checks `value` for `name` (the `name.i` form sets one component
  // of a vector that is already set). `lengths` gives model-dependent lengths.
  void set(const std::string& name, const std::string& value);
  void set_vector(const std::string& name, const std::vector<double>& value);
  void set_length(const std::string& name, int length);  // for length-0 specs
  // The bodies a pattern's `<body>` may be (every body but the world, named `world`) and each
  // pattern parameter's value in the model as loaded, its default, by name.
  void set_bodies(const std::string& world, const std::vector<std::string>& bodies,
                  std::map<std::string, std::vector<double>> defaults);

  bool is_set(const std::string& name) const;
  double number(const std::string& name) const;  // value, else default; throws if neither
  int integer(const std::string& name) const;
  const std::vector<double>& vector(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  // the pattern parameters (model.<body>.*) that are set, by name
  std::map<std::string, std::vector<double>> pattern_values() const;

  // every set value and every default of the fixed names, and the pattern parameters that are
  // set, for the summary's "settings"
  nlohmann::json effective() const;

 private:
  // `label` names the parameter as it was given (a component "name.i")
  void check(const ParameterSpec& spec, const std::vector<double>& v,
             const std::string& label) const;
  void check_value(const ParameterSpec& spec, double x, const std::string& label) const;
  // parameter_spec, and for a pattern name the check that its body is one of bodies_
  const ParameterSpec& spec(const std::string& name) const;
  void set_component(const std::string& base, const std::string& index, double value);
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::string> texts_;
  std::map<std::string, int> lengths_;
  std::string world_;
  std::vector<std::string> bodies_;
  std::map<std::string, std::vector<double>> pattern_defaults_;
};

}  // namespace gymsim
