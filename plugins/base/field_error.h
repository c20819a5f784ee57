// Errors that name what is at fault in the library's own terms.
//
// A FileError is about a file that cannot be read or written; its error_code() is the errno
// of why (ENOENT for a file that does not exist, EACCES, EISDIR, ...; 0 for another reason),
// so a caller can tell a missing file from the rest (the Python module raises
// FileNotFoundError for it).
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

class FileError : public std::runtime_error {
 public:
  FileError(const std::string& message, int error_code)
      : std::runtime_error(message), error_code_(error_code) {}
  int error_code() const { return error_code_; }

 private:
  int error_code_;
};

}  // namespace gymsim
