// gymsim: simulation and control of underactuated link chains on MuJoCo.
// Parses the command line, runs one subcommand, turns every error into one line
// on stderr and a non-zero exit.
#include <unistd.h>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "tools/commands.h"

namespace gymsim::tools {

void progress_line(const std::string& text) {
  if (isatty(fileno(stderr))) {
    std::fprintf(stderr, "\r%s\033[K", text.c_str());
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
}

void progress_done() {
  if (isatty(fileno(stderr))) std::fprintf(stderr, "\n");
}

}  // namespace gymsim::tools

int main(int argc, char** argv) {
  using namespace gymsim::tools;
  CLI::App app{"gymsim: simulation and control of underactuated link chains (MuJoCo 2.2)",
               "gymsim"};
  app.require_subcommand(1);
  std::map<CLI::App*, Command> commands;
  auto add = [&](Command (*adder)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    Command c = adder(app);
    commands[app.get_subcommands({}).at(before)] = std::move(c);
  };
  add(add_run);
  add(add_shoot);
  add(add_genmodel);
  add(add_linearize);
  add(add_lyapunov);
  add(add_sweep);
  add(add_bench);
  add(add_render);
  add(add_stick);
  add(add_plot);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "gymsim: %s (see gymsim --help)\n", e.what());
    return 2;
  }
  try {
    for (auto& [sub, run] : commands) {
      if (sub->parsed()) return run();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gymsim: %s\n", e.what());
    return 1;
  }
  return 2;
}
