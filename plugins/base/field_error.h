// Errors that name what is at fault in the library's own terms.
//
// A message names a field of the library (a settings member, an argument) in backquotes:
// `fps` must be in [1, 1000]; `vary` x: NAME=LO:HI needs `samples` M. The library never names a
// command-line flag: the command line replaces each quoted field by its flag when it prints the
// message (tools/gymsim.cc). A FieldError is such an error about one field: what() is the
// quoted field, a space and the message.
#pragma once

#include <stdexcept>
#include <string>

namespace gymsim {

class FieldError : public std::invalid_argument {
 public:
  FieldError(std::string field, std::string message)
      : std::invalid_argument("`" + field + "` " + message),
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
