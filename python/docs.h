// The Python functions' help: for each argument the command line has, its own --help text
// (taken from the subcommand's options, so the two never differ), then what is Python's own.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace gymsim::python {

class Docs {
 public:
  Docs();  // the command line's subcommands, for their texts

  std::string run() const;
  std::string shoot() const;
  std::string linearize() const;
  std::string lyapunov() const;
  std::string genmodel() const;
  std::string sweep() const;
  std::string render() const;
  std::string stick() const;

 private:
  // an argument: its Python name, the subcommand's option for it ("" for none) and what Python
  // adds to (or, without an option, says instead of) that option's text
  struct Argument {
    std::string name, option, text;
  };
  std::string describe(const std::string& command, const std::vector<Argument>& arguments,
                       const std::string& returns) const;

  CLI::App app_;
};

}  // namespace gymsim::python
