// The `gymsim` subcommands. Each adds itself to the CLI11 app and returns the function that runs
// it once the arguments are parsed (returning the exit status), with the flags of the library's
// fields whose names differ from their flags.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "plugins/base/progress.h"
#include "plugins/scenario/scenario.h"
#include "plugins/sim/closed_loop.h"

namespace gymsim::tools {

struct Command {
  std::function<int()> run;
  // field => flag, for the fields an error may name ("video" => "-o"); any other field `f`
  // is the flag --f (underscores as dashes) when the subcommand has it
  std::map<std::string, std::string> flags;
};

Command add_run(CLI::App& app);
Command add_shoot(CLI::App& app);
Command add_genmodel(CLI::App& app);
Command add_convert(CLI::App& app);
Command add_linearize(CLI::App& app);
Command add_lyapunov(CLI::App& app);
Command add_sweep(CLI::App& app);
Command add_bench(CLI::App& app);
Command add_render(CLI::App& app);  // render and stick: tools/cmd_render.cc
Command add_stick(CLI::App& app);
Command add_plot(CLI::App& app);
Command add_parameters(CLI::App& app);

// The scenario arguments of run, render and stick: the file, --set K=V..., --duration S.
struct ScenarioArgs {
  std::string path;
  std::vector<std::string> sets;
  std::optional<double> duration;

  // the arguments with the texts of `doc` (run_doc(), render_doc(), ...)
  void add_to(CLI::App* c, const CommandDoc& doc);
  Scenario load() const;  // with --duration as run.duration

  // the flags of the fields a scenario's errors name: overrides (--set); its parameters
  // (`run.duration`, say) are named as they are
  static std::map<std::string, std::string> flags();
};

// The run's summary on stdout; the exit status: kExitRunNotOk (with one line on stderr) when
// the run did not end ok.
int report_run(const nlohmann::json& summary, const RunResult& result, const char* command);

// The numbers of a comma-separated flag value (parse_numbers); an error names the flag.
std::vector<double> numbers_of(const char* flag, const std::string& text);

// Checks that `path` ("" for none) can be written, before any work (the probe leaves no file).
void probe_output(const std::string& path);

// A file a command reads or writes, and the flag (or argument) that names it.
struct NamedFile {
  std::string flag, path;
  bool output = true;
};
// Throws std::invalid_argument, before any work, when two of `files` ("" paths skipped) that
// include an output are one file (after "." and "..", symbolic links and hard links): one name for
// two outputs would keep only the last written, an output on an input would overwrite it.
void check_distinct_files(const std::vector<NamedFile>& files);

// One-line progress on stderr, overwritten in place when stderr is a terminal.
void progress_line(const std::string& text);
// The line saying what a job is about to do ("run: S, controller ddfc, 300 s, out DIR"): on a
// terminal only, so that in a log or a pipe an error line comes alone.
void progress_header(const std::string& text);
void progress_done();
// erases a progress line left on a terminal, so that an error line stands alone
void progress_clear();
// "WHAT: t = .. / .. s (..%), N sections"
Progress progress_for(const char* what);
// each line of news (a design candidate tried) as a progress line on a terminal, and nowhere
// else: a log keeps one line per outcome, and the summary or the error line lists them all
Notify notes_to_stderr();

// A file gymsim ships ("models", "tools/plot.py"): the installed copy beside the executable
// (BIN/../share/gymsim/RELATIVE) when there is one, else the source tree's.
std::string shipped_path(const std::string& relative);

// Runs a matplotlib script of tools/ with python3 ($GYMSIM_PYTHON overrides); what it printed on
// stdout. Throws one line when it did not succeed: the script's own `gymsim: ` line when it
// wrote just that on stderr, else what went wrong (python3 could not be started, exited non-zero
// without that line, was killed, wrote anything on stderr).
std::string run_figure_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace gymsim::tools
