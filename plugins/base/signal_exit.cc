#include "plugins/base/signal_exit.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <thread>

#include "plugins/base/atomic_file.h"

namespace gymsim {
namespace fs = std::filesystem;

int remove_own_temporaries() {
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it("/proc/self/fd", ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code link_ec;
    const fs::path open = fs::read_symlink(it->path(), link_ec);
    if (link_ec || !open.is_absolute()) continue;  // a pipe, a socket, a deleted file
    // the outermost component that is this process's temporary: a file, or a folder being built
    fs::path prefix;
    for (const fs::path& part : open) {
      prefix /= part;
      if (is_own_temporary(part.string())) {
        std::error_code gone;
        if (fs::remove_all(prefix, gone) > 0) ++removed;
        break;
      }
    }
  }
  return removed;
}

namespace {

// the signals taken
sigset_t signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

}  // namespace

SignalExit::SignalExit(const char* program) {
  const sigset_t set = signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([program, set] {
    int signal = 0;
    if (sigwait(&set, &signal) != 0) return;
    const int removed = remove_own_temporaries();
    const std::string what = signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "SIGHUP";
    std::fprintf(stderr,
                 "%s: interrupted by %s; %d unfinished output(s) removed, the old ones kept\n",
                 program, what.c_str(), removed);
    std::fflush(stderr);
    _exit(128 + signal);
  }).detach();
}

}  // namespace gymsim
