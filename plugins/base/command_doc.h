// What a command of gymsim is and what its arguments mean, in the library's own terms, for both
// front ends: the command line shows them as its subcommands' help, the Python module as its
// functions' docstrings. An argument is named by the field it fills (the command line's flag
// is that name with dashes for underscores, the Python keyword is the name); its text says what it
// means, with units in brackets, in no front end's syntax (each adds its own: "name=value
// (repeatable)", "a dict"). Defaults are not written here: each front end shows the struct's.
#pragma once

#include <string>
#include <vector>

namespace gymsim {

struct ArgumentDoc {
  std::string name;
  std::string doc;
};

struct CommandDoc {
  std::string name;         // the subcommand, the Python function
  std::string description;  // one line
  std::vector<ArgumentDoc> arguments;

  // the text of `argument`; std::logic_error for an argument the command does not have
  const std::string& operator[](const std::string& argument) const;
};

}  // namespace gymsim
