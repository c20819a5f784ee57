// Errors that name what is at fault in the library's own terms: FieldError
// (controllers/field_error.h) for a bad value of a named field, FileError for a file.
//
// A FileError is about a file that cannot be read or written; its error_code() is the errno
// of why (ENOENT for a file that does not exist, EACCES, EISDIR, ...; 0 for another reason),
// so a caller can tell a missing file from the rest (the Python module raises
// FileNotFoundError for it).
//
// A message names a field of the library (a settings member, an argument) in backquotes:
// `fps` must be in [1, 1000]; `vary` x: NAME=LO:HI needs `samples` M. The library never names a
// command-line flag: the command line replaces each quoted field by its flag when it prints the
// message (tools/gymsim.cc).
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "controllers/field_error.h"

namespace gymsim {

class FileError : public std::runtime_error {
 public:
  FileError(const std::string& message, int error_code)
      : std::runtime_error(message), error_code_(error_code) {}
  int error_code() const { return error_code_; }

 private:
  int error_code_;
};

// `message` with each field it quotes (`fps`) named for a reader: as name(field) says, or when
// that has no name for it, a scenario parameter (a dotted name: `run.duration`) as "parameter
// run.duration" (the first one; later ones as "run.duration") and any other field as it is, without
// the quotes. The command line names flags
// this way, the Python module keyword arguments.
std::string with_field_names(
    const std::string& message,
    const std::function<std::optional<std::string>(const std::string& field)>& name);

}  // namespace gymsim
