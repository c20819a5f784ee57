// The Python functions' help: for each argument the library's own text (its CommandDoc, which
// the command line's help shows too, so the two never differ), then what is Python's own.
#pragma once

#include <string>
#include <vector>

#include "plugins/base/command_doc.h"

namespace gymsim::python {

class Docs {
 public:
  std::string run() const;
  std::string design() const;
  std::string shoot() const;
  std::string linearize() const;
  std::string lyapunov() const;
  std::string genmodel() const;
  std::string sweep() const;
  std::string render() const;
  std::string stick() const;

 private:
  // an argument: its Python name, the command's argument for it ("" for none) and what Python
  // adds to (or, without one, says instead of) that argument's text
  struct Argument {
    std::string name, argument, text;
  };
  static std::string describe(const CommandDoc& command, const std::vector<Argument>& arguments,
                              const std::string& returns);
};

}  // namespace gymsim::python
