// gymsim parameters: every scenario parameter, from the one table the library checks them with.
#include <iostream>
#include <nlohmann/json.hpp>

#include "plugins/base/exit_status.h"
#include "plugins/scenario/parameter_table.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

nlohmann::json spec_json(const ParameterSpec& s) {
  const char* const kinds[] = {"number", "vector", "text"};
  nlohmann::json j = {{"name", s.name},
                      {"kind", kinds[static_cast<int>(s.kind)]},
                      {"units", s.units},
                      {"doc", s.doc}};
  if (!s.default_doc.empty()) {
    j["default"] = s.default_doc;
  } else if (s.kind == ParameterSpec::Kind::text) {
    j["default"] = s.default_text;
  } else {
    j["default"] = s.kind == ParameterSpec::Kind::number ? nlohmann::json(s.default_value.at(0))
                                                         : nlohmann::json(s.default_value);
  }
  if (s.kind == ParameterSpec::Kind::text) {
    if (!s.choices.empty()) j["choices"] = s.choices;
  } else {
    j["range"] = {s.lo, s.hi};
    j["whole"] = s.integer;
  }
  return j;
}

}  // namespace

Command add_parameters(CLI::App& app) {
  auto markdown = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand(
      "parameters", "every scenario parameter: name, default, units, range and meaning");
  c->add_flag("--markdown", *markdown, "as the table of docs/parameters.md");
  auto run = [markdown] {
    if (*markdown) {
      std::cout << parameter_table_markdown();
      return kExitOk;
    }
    nlohmann::json j = nlohmann::json::array();
    const ParameterTable& t = parameter_table();
    for (const ParameterSpec& s : t.specs) j.push_back(spec_json(s));
    for (const ParameterSpec& s : t.patterns) j.push_back(spec_json(s));
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
