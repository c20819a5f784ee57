// Named parameters: `group.name` values, checked against a table of specs (name, kind, length,
// range, default, units, meaning) before anything uses them. A scenario's <custom> entries and
// the overrides "name=value" of the command line and of Python fill them
// (scenario/scenario.h); the table a program knows is scenario/parameter_table.h, made of the
// specs that each part of gymsim binds to its settings struct (base/parameter_binding.h).
//
// Every error is a FieldError naming the parameter (`section.direction` = 3 is outside [-1, 1]): an
// unknown name, a value of the wrong length, out of range, not finite, or not a whole number
// where one is needed.
//
// Besides the fixed names, a pattern names one parameter per body of the model:
// `model.<body>.mass` names model.link2.mass. Its default is the model's own value, and a body
// the model does not have is an error naming the parameter.
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gymsim {

struct ParameterSpec {
  enum class Kind { number, vector, text };
  // the length of a vector: a fixed number, any, or the model's (set by Parameters::set_sizes)
  enum class Length { fixed, any, nq, nv, actuated };

  std::string name;
  Kind kind = Kind::number;
  std::string units;
  std::string doc;
  std::vector<double> default_value;  // number/vector; empty: derived when unset (default_doc)
  std::string default_text;           // text
  std::string default_doc;            // the default in words, where the value is not fixed
  Length sized = Length::fixed;
  int length = 1;  // a fixed vector length
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool integer = false;
  bool lo_open = false;              // (lo, hi]: lo itself is outside
  std::vector<std::string> choices;  // text: the allowed values
  // number: words that stand for a value outside [lo, hi] ("auto" for 0)
  std::vector<std::pair<std::string, double>> words;
};

// Every parameter a program knows: the fixed names, and the patterns whose name holds `<body>`
// where a body's name goes.
struct ParameterTable {
  std::vector<ParameterSpec> specs;
  std::vector<ParameterSpec> patterns;

  // the spec of a fixed name or the pattern a name has the form of; FieldError for another
  const ParameterSpec& find(const std::string& name) const;
  // whether a name is this table's to judge: one of its names or patterns, a name in one of its
  // namespaces (what comes before the first dot: `run.duraton` is a misspelt one of ours), or
  // a dotless name within two edits of a dotless one of its names (`controler`). Other names
  // are other programs' settings (Gymnasium's `frame_skip`).
  bool is_own(const std::string& name) const;
};

// the body a name of the form of `pattern` names (model.link2.mass: link2), "" for another form
std::string pattern_body(const ParameterSpec& pattern, const std::string& name);

class Parameters {
 public:
  // values of the parameters of `table`, which must outlive this
  explicit Parameters(const ParameterTable& table);

  // Parses and checks `value` for `name` (the `name.i` form sets one component of a vector that
  // is already set).
  void set(const std::string& name, const std::string& value);
  void set_vector(const std::string& name, const std::vector<double>& value);
  // the model's sizes, for the vectors whose length is the model's
  void set_sizes(int nq, int nv, int actuated);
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
  // the vector length `spec` needs (-1: any)
  int length_of(const ParameterSpec& spec) const;
  // the table's spec, and for a pattern name the check that its body is one of bodies_
  const ParameterSpec& spec(const std::string& name) const;
  void set_component(const std::string& base, const std::string& index, double value);

  const ParameterTable* table_;
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::string> texts_;
  int nq_ = -1, nv_ = -1, actuated_ = -1;  // -1: not known yet
  std::string world_;
  std::vector<std::string> bodies_;
  std::map<std::string, std::vector<double>> pattern_defaults_;
};

}  // namespace gymsim
