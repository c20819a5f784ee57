// gymsim plot: the papers' figures from a run's CSVs, drawn by tools/plot.py (matplotlib, Agg
// backend).
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>

#include "plugins/base/exit_status.h"
#include "plugins/base/field_error.h"
#include "tools/commands.h"

extern char** environ;

namespace gymsim::tools {
namespace {

// the interpreter: $GYMSIM_PYTHON, else the python3 found when gymsim was configured
std::string python() {
  const char* env = std::getenv("GYMSIM_PYTHON");
  return env && *env ? env : GYMSIM_PYTHON;
}

std::runtime_error system_error(const char* call) {
  return std::runtime_error(std::string("plot: ") + call + ": " + std::strerror(errno));
}

// what a child printed, and how it ended (as waitpid gives it)
struct Output {
  int status = 0;
  std::string out, err;
};

// reads the two pipes to their ends, whichever has something, and closes them
void drain(int out_fd, int err_fd, Output& o) {
  pollfd fds[2] = {{out_fd, POLLIN, 0}, {err_fd, POLLIN, 0}};
  std::string* text[2] = {&o.out, &o.err};
  char buffer[4096];
  while (fds[0].fd >= 0 || fds[1].fd >= 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      throw system_error("poll");
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        text[i]->append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
      }
    }
  }
}

// runs argv[0] (searched on PATH) with its stdout and stderr captured, and without Python's
// bytecode files (a script of tools/ imports another, which would leave tools/__pycache__ in the
// source tree)
Output spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::string no_bytecode = "PYTHONDONTWRITEBYTECODE=1";
  std::vector<char*> env{no_bytecode.data()};
  for (char** e = environ; *e; ++e) env.push_back(*e);
  env.push_back(nullptr);
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw system_error("pipe");
  if (pipe2(err, O_CLOEXEC) != 0) {
    const std::runtime_error e = system_error("pipe");
    close(out[0]);
    close(out[1]);
    throw e;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  // the child takes Ctrl-C itself (gymsim blocks it for its signal thread: signal_exit.h), and
  // removes its own temporaries then (tools/figure_support.py)
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  const sigset_t none = [] {
    sigset_t s;
    sigemptyset(&s);
    return s;
  }();
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = 0;
  const int e = posix_spawnp(&pid, argv[0], &actions, &attr, argv.data(), env.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  close(out[1]);
  close(err[1]);
  if (e != 0) {
    close(out[0]);
    close(err[0]);
    throw std::runtime_error("plot needs python3 with matplotlib: cannot run " + args[0] + ": " +
                             std::strerror(e));
  }
  Output o;
  drain(out[0], err[0], o);
  while (waitpid(pid, &o.status, 0) < 0) {
    if (errno != EINTR) throw system_error("waitpid");
  }
  return o;
}

// the lines of `text` that are not blank, each without its end and with any other control
// character as a space, cut at 300 characters
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, std::min<size_t>(end - start, 300));
    for (char& c : line) c = static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    if (line.find_first_not_of(' ') != std::string::npos) lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

// the one line the user sees for a child that did not end cleanly (exit 0, nothing on
// stderr), or "" when it did: its own `gymsim: ` line when it wrote just that, else what
// happened
std::string failure(const std::string& who, const Output& o) {
  if (WIFSIGNALED(o.status)) {
    return fmt::format("plot: {} was killed by signal {} ({})", who, WTERMSIG(o.status),
                       strsignal(WTERMSIG(o.status)));
  }
  const int code = WEXITSTATUS(o.status);
  const std::vector<std::string> lines = lines_of(o.err);
  if (code != 0 && lines.size() == 1 && lines[0].rfind("gymsim: ", 0) == 0) {
    return lines[0].substr(8);
  }
  if (lines.empty()) {
    return code == 0 ? ""
                     : fmt::format(
                           "plot: {} exited with status {} without a message (is it "
                           "python3 with matplotlib?)",
                           who, code);
  }
  if (code == 0) {
    return fmt::format("plot: {} wrote on stderr although it exited with status 0: {}", who,
                       lines.front());
  }
  return fmt::format("plot: {} exited with status {}; the last of its {} line(s) on stderr: {}",
                     who, code, lines.size(), lines.back());
}

void check_finite(const std::optional<double>& time, const char* field) {
  if (time && !std::isfinite(*time))
    throw FieldError(field, fmt::format("must be a finite time [s], not {}", *time));
}

}  // namespace

std::string run_figure_script(const std::string& script, const std::vector<std::string>& args) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    throw std::runtime_error("the figure script " + script + " is missing");
  }
  std::vector<std::string> argv = {python(), script};
  argv.insert(argv.end(), args.begin(), args.end());
  const Output o = spawn(argv);
  const std::string failed = failure(argv[0], o);
  if (!failed.empty()) throw std::runtime_error(failed);
  return o.out;
}

Command add_plot(CLI::App& app) {
  struct Args {
    std::string rundir;
    std::optional<std::string> out;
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
    check_finite(args->from, "from");
    check_finite(args->to, "to");
    if (args->out && args->out->empty()) throw FieldError("out", "must name a directory");
    std::error_code ec;
    if (!std::filesystem::is_directory(args->rundir, ec))
      throw std::runtime_error("plot: " + args->rundir + ": no such run directory");
    std::vector<std::string> argv = {args->rundir};
    if (args->from) argv.insert(argv.end(), {"--from", fmt::format("{}", *args->from)});
    if (args->to) argv.insert(argv.end(), {"--to", fmt::format("{}", *args->to)});
    if (args->out) argv.insert(argv.end(), {"--out", *args->out});
    // the script prints the JSON of the figures it wrote, or its one-line error
    const nlohmann::json j = nlohmann::json::parse(
        run_figure_script(shipped_path("tools/plot.py"), argv), nullptr, false);
    if (!j.is_object() || !j.contains("figures")) {
      throw std::runtime_error("plot: " + python() +
                               " exited with status 0 without printing the figures' JSON (is it "
                               "python3 with matplotlib?)");
    }
    std::cout << j.dump(2) << std::endl;
    return kExitOk;
  };
  return {run, {}};
}

}  // namespace gymsim::tools
