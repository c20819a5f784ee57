// gymsim plot RUNDIR [--from S] [--to S] [--out DIR]: the papers' figures from
// a run's CSVs, drawn by tools/plot.py (matplotlib, Agg backend).
#include <spawn.h>
#include <sys/wait.h>

#include <fmt/format.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "tools/commands.h"

extern char** environ;

namespace gymsim::tools {
namespace {

// the interpreter: $GYMSIM_PYTHON, else the python3 found when gymsim was configured
std::string python() {
  const char* env = std::getenv("GYMSIM_PYTHON");
  return env && *env ? env : GYMSIM_PYTHON;
}

// runs argv[0] (searched on PATH), passing stdout and stderr through; its exit status
int spawn(const std::vector<std::string>& args) {
  std::fflush(stdout);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int e = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (e != 0) {
    throw std::runtime_error("plot needs python3 with matplotlib: cannot run " + args[0] + ": " +
                             std::strerror(e));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  throw std::runtime_error("plot: " + args[0] + " was killed by signal " +
                           std::to_string(WTERMSIG(status)));
}

}  // namespace

int run_figure_script(const std::string& script, const std::vector<std::string>& args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    throw std::runtime_error("the figure script " + script + " is missing");
  }
  std::vector<std::string> argv = {python(), script};
  argv.insert(argv.end(), args.begin(), args.end());
  return spawn(argv);
}

Command add_plot(CLI::App& app) {
  struct Args {
    std::string rundir, out;
    std::optional<double> from, to;
  };
  auto args = std::make_shared<Args>();
  CLI::App* c = app.add_subcommand(
      "plot", "PNG figures of a run directory: phase portraits, inputs, one period, Poincare");
  c->add_option("rundir", args->rundir, "a directory written by gymsim run")->required();
  c->add_option("--from", args->from, "start of the time window [s] (default: the run's start)");
  c->add_option("--to", args->to, "end of the time window [s] (default: the run's end)");
  c->add_option("--out", args->out, "output directory (default RUNDIR/figures)");
  auto run = [args] {
    std::error_code ec;
    if (!std::filesystem::is_directory(args->rundir, ec))
      throw std::runtime_error("plot: " + args->rundir + ": no such run directory");
    std::vector<std::string> argv = {args->rundir};
    if (args->from) argv.insert(argv.end(), {"--from", fmt::format("{}", *args->from)});
    if (args->to) argv.insert(argv.end(), {"--to", fmt::format("{}", *args->to)});
    if (!args->out.empty()) argv.insert(argv.end(), {"--out", args->out});
    // the script prints the JSON, or its one-line error
    return run_figure_script(GYMSIM_PLOT_SCRIPT, argv);
  };
  return {run, {}};
}

}  // namespace gymsim::tools
