// Runs fn(i, worker) for i in [0, count) on `threads` threads, the calling thread one of them,
// each with its own worker state made by make_worker() (a Simulator, say: one mjData per
// thread).
// Each index is computed by exactly one call, so results written to slot i are
// the same whatever the thread count. The first exception is rethrown.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "plugins/base/field_error.h"
#include "plugins/base/progress.h"

namespace gymsim {

inline int resolve_threads(int threads) {
  if (threads > 0) return threads;
  return std::max(1u, std::thread::hardware_concurrency());
}

// The most worker threads a job may ask for: 256, or one per core where there are more.
// Threads beyond the cores only take turns on them (each with its own mjData).
inline int max_threads() { return std::max(256, resolve_threads(0)); }

// throws FieldError (`threads`) unless threads is 0 (one per core) to max_threads()
inline void check_threads(int threads) {
  if (threads < 0 || threads > max_threads()) {
    throw FieldError("threads", "= " + std::to_string(threads) + " must be from 1 to " +
                                    std::to_string(max_threads()) + " (0: one per core)");
  }
}

// `interrupt` (base/progress.h) is for the calling thread while it waits for the others: polled
// every 5 ms until they finish, so a job whose work polls it too (its simulators') stops soon
// after an interrupt even when the calling thread has no index left; what it throws is
// rethrown, after every thread has stopped.
template <class MakeWorker, class Fn>
void parallel_for(long count, int threads, MakeWorker make_worker, Fn fn,
                  const Interrupt& interrupt = {}) {
  const int n = static_cast<int>(std::min<long>(resolve_threads(threads), std::max(1L, count)));
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto stop = [&](std::exception_ptr why) {
    std::lock_guard<std::mutex> lock(error_mutex);
    if (!error) error = std::move(why);
    next = count;
  };
  auto work = [&] {
    try {
      auto worker = make_worker();
      for (long i; (i = next.fetch_add(1)) < count;) fn(i, worker);
    } catch (...) {
      stop(std::current_exception());
    }
  };
  if (n == 1) {
    work();
  } else {
    std::mutex done_mutex;
    std::condition_variable done;
    int running = n - 1;
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) {
      pool.emplace_back([&] {
        work();
        std::lock_guard<std::mutex> lock(done_mutex);
        if (--running == 0) done.notify_one();
      });
    }
    work();
    bool polling = static_cast<bool>(interrupt);
    std::unique_lock<std::mutex> lock(done_mutex);
    while (!done.wait_for(lock, std::chrono::milliseconds(5), [&] { return running == 0; })) {
      if (!polling) continue;
      lock.unlock();
      try {
        interrupt();
      } catch (...) {
        polling = false;
        stop(std::current_exception());
      }
      lock.lock();
    }
    lock.unlock();
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace gymsim
