// How long work reports progress: through callbacks the caller passes in (the command line
// prints them on stderr), never by printing from the library.
#pragma once

#include <chrono>
#include <functional>
#include <string>

namespace gymsim {

// progress(t, duration, sections) of a simulation, every couple of wall-clock seconds
using Progress = std::function<void(double t, double duration, long sections)>;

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
