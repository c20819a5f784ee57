// How long work reports progress: through callbacks the caller passes in (the command line
// prints them on stderr), never by printing from the library. And how a caller stops it early:
// an Interrupt the work polls between its steps.
#pragma once

#include <fmt/format.h>

#include <chrono>
#include <functional>
#include <string>

namespace gymsim {

// progress(t, duration, sections) of a simulation, every couple of wall-clock seconds
using Progress = std::function<void(double t, double duration, long sections)>;

// a simulation's progress line, "WHAT: t = 12.0 / 60.0 s (20%), 17 sections"
inline std::string progress_text(const char* what, double t, double duration, long sections) {
  return fmt::format("{}: t = {:.1f} / {:.1f} s ({:.0f}%), {} sections", what, t, duration,
                     100 * t / duration, sections);
}

// Polled by long work between its steps (every step of a simulation, from whichever thread
// runs it: a run's, a shooting's, a linearization's, a design's trials); it throws Interrupted
// to stop the work there. The Python module stops its calls on KeyboardInterrupt through it.
// Empty: never.
using Interrupt = std::function<void()>;

// What an Interrupt throws when the caller asked for a stop. Not a std::exception (as Python's
// KeyboardInterrupt is no Exception): the work's handlers of a failed attempt (a design
// candidate, a shooting seed, a sweep's row) catch std::exception and go on to the next, and a
// stop must pass them all.
struct Interrupted {
  const char* what() const noexcept { return "interrupted"; }
};

// one line of news from a long job (a design candidate tried, say)
using Notify = std::function<void(const std::string& line)>;

// Lets a report through at most once per interval of wall-clock time.
class ProgressClock {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ProgressClock(Clock::duration interval = std::chrono::seconds(2))
      : interval_(interval), last_(Clock::now()) {}

  // true (and the interval restarts) once more than the interval has passed since the last
  bool due() {
    const Clock::time_point now = Clock::now();
    if (now - last_ <= interval_) return false;
    last_ = now;
    return true;
  }

 private:
  Clock::duration interval_;
  Clock::time_point last_;
};

}  // namespace gymsim
