#include "plugins/base/field_error.h"

#include <regex>

namespace gymsim {

std::string with_field_names(
    const std::string& message,
    const std::function<std::optional<std::string>(const std::string& field)>& name) {
  static const std::regex quoted("`([A-Za-z0-9_.<>]+)`");
  std::string out;
  bool first_parameter = true;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), quoted), end; it != end; ++it) {
    out.append(last, message.cbegin() + it->position());
    const std::string field = (*it)[1];
    const std::optional<std::string> named = name ? name(field) : std::nullopt;
    if (named) {
      out += *named;
    } else {
      const bool parameter = field.find('.') != std::string::npos;
      out += (parameter && first_parameter ? "parameter " : "") + field;
      first_parameter = first_parameter && !parameter;
    }
    last = message.cbegin() + it->position() + it->length();
  }
  out.append(last, message.cend());
  return out;
}

}  // namespace gymsim
