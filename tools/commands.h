// The `gymsim` subcommands. Each adds itself to the CLI11 app and returns the
// function that runs it once the arguments are parsed (returning the exit code).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace gymsim::tools {

using Command = std::function<int()>;

Command add_run(CLI::App& app);
Command add_shoot(CLI::App& app);
Command add_genmodel(CLI::App& app);
Command add_linearize(CLI::App& app);
Command add_lyapunov(CLI::App& app);
Command add_sweep(CLI::App& app);
Command add_bench(CLI::App& app);
Command add_render(CLI::App& app);  // render and stick: tools/cmd_render.cc
Command add_stick(CLI::App& app);
Command add_plot(CLI::App& app);

// Runs a matplotlib script of tools/ with python3 ($GYMSIM_PYTHON overrides);
// its exit status. Throws when python3 cannot be started.
int run_figure_script(const std::string& script, const std::vector<std::string>& args);

// one-line progress on stderr, overwritten in place when stderr is a terminal
void progress_line(const std::string& text);
void progress_done();

}  // namespace gymsim::tools
