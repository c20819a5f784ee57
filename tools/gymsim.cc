// gymsim: simulation and control of underactuated link chains on MuJoCo.
// Parses the command line, runs one subcommand, turns every error into one line on stderr and a
// non-zero exit, naming the flags where the library names its fields.
#include <csignal>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include "plugins/base/exit_status.h"
#include "plugins/base/field_error.h"
#include "plugins/base/signal_exit.h"
#include "tools/commands.h"

namespace {

using gymsim::tools::Command;

// each `field` of a library message as the flag the subcommand has for it
std::string with_flags(const std::string& message, const CLI::App& sub, const Command& command) {
  return gymsim::with_field_names(
      message, [&](const std::string& field) -> std::optional<std::string> {
        const auto named = command.flags.find(field);
        if (named != command.flags.end()) return named->second;
        std::string flag = "--" + field;
        for (char& c : flag) c = c == '_' ? '-' : c;
        if (field.find('.') == std::string::npos && sub.get_option_no_throw(flag)) return flag;
        return std::nullopt;
      });
}

// "unknown subcommand 'x' (one of: run, ...)" when the first argument is a word that names
// no subcommand, "unknown option" when it is an option gymsim itself lacks; "" otherwise
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  if (argc < 2) return "";
  if (argv[1][0] == '-') {
    return "unknown option '" + std::string(argv[1]) +
           "' before the subcommand (gymsim takes only --help and --version there)";
  }
  std::string names;
  for (const CLI::App* sub : app.get_subcommands({})) {
    if (sub->get_name() == argv[1]) return "";
    names += (names.empty() ? "" : ", ") + sub->get_name();
  }
  return "unknown subcommand '" + std::string(argv[1]) + "' (one of: " + names + ")";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gymsim::tools;
  // a file grown past the size limit (ulimit -f) fails its write with EFBIG, reported as one
  // line and with the old output kept, instead of killing gymsim
  std::signal(SIGXFSZ, SIG_IGN);
  // Ctrl-C, kill, a closed terminal: one line, the unfinished outputs removed (before any thread)
  const gymsim::SignalExit signals("gymsim");
  CLI::App app{"gymsim: simulation and control of underactuated link chains (MuJoCo 2.2)",
               "gymsim"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gymsim " GYMSIM_VERSION);
  std::map<CLI::App*, Command> commands;
  for (Command (*adder)(CLI::App&) :
       {add_run, add_shoot, add_genmodel, add_convert, add_linearize, add_lyapunov, add_sweep,
        add_bench, add_render, add_stick, add_plot, add_parameters}) {
    const size_t before = app.get_subcommands({}).size();
    Command c = adder(app);
    commands[app.get_subcommands({}).at(before)] = std::move(c);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string unknown = unknown_subcommand(app, argc, argv);
    std::fprintf(stderr, "gymsim: %s (see gymsim --help)\n",
                 unknown.empty() ? e.what() : unknown.c_str());
    return gymsim::kExitUsage;
  }
  for (auto& [sub, command] : commands) {
    if (!sub->parsed()) continue;
    try {
      return command.run();
    } catch (const std::exception& e) {
      progress_clear();
      std::fprintf(stderr, "gymsim: %s\n", with_flags(e.what(), *sub, command).c_str());
      return gymsim::kExitError;
    }
  }
  return gymsim::kExitUsage;
}
