// Ctrl-C, kill and a closed terminal in the command line: SIGINT, SIGTERM and SIGHUP end the
// process with one line on stderr and exit status 128 + the signal (130, 143, 129), after
// removing the temporaries this process was writing (remove_own_temporaries), so an interrupted
// job leaves the old outputs as they were and no *.partial behind. SIGKILL cannot be caught: its
// temporaries go when the next writer of the same output runs (atomic_file.h).
//
// The signals are blocked in every thread and taken by one thread of its own (sigwait), so the
// cleanup runs as ordinary code, never inside a signal handler.
#pragma once

namespace gymsim {

// Removes every temporary of this process (NAME.<host>.<pid>.<hex>.partial, atomic_file.h) that
// it holds open, or that holds a file it holds open (a run directory being built); returns how
// many it removed.
int remove_own_temporaries();

class SignalExit {
 public:
  // Call first in main, before any thread starts: the threads made later inherit the blocked
  // signals. `program` begins the line ("gymsim: interrupted by SIGINT ...").
  explicit SignalExit(const char* program);
  SignalExit(const SignalExit&) = delete;
  SignalExit& operator=(const SignalExit&) = delete;
};

}  // namespace gymsim
