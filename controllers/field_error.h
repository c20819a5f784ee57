// The one error type for a bad value of a named field: a settings member, a function's argument
// or a scenario parameter. Every layer throws it (controllers/ is the lowest, so it lives here).
//
// The message names the field in backquotes: what() is "`fps` must be in [1, 1000]". The library
// names its own fields; whoever bound a field to an outside name renames the error on the way
// out: a parameter table turns `joint` into `section.joint` (base/parameter_binding.h),
// the command line turns a field into its flag (`fps` into the flag of that name) and the
// Python module into the keyword argument.
#pragma once

#include <stdexcept>
#include <string>

namespace gymsim {

class FieldError : public std::invalid_argument {
 public:
  // what() is the quoted field, a space and the message (no space before a message that
  // starts with ':')
  FieldError(std::string field, std::string message)
      : std::invalid_argument("`" + field + "`" + (message.rfind(':', 0) == 0 ? "" : " ") +
                              message),
        field_(std::move(field)),
        message_(std::move(message)) {}

  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  // what() without the field
  // the same error about `field` (a caller's name for it: a parameter that filled it, say)
  FieldError renamed(std::string field) const { return FieldError(std::move(field), message_); }

 private:
  std::string field_, message_;
};

}  // namespace gymsim
