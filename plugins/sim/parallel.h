// Runs fn(i, worker) for i in [0, count) on `threads` threads, the calling thread one of them,
// each with its own worker state made by make_worker() (a Simulator, say: one mjData per
// thread).
// Each index is computed by exactly one call, so results written to slot i are
// the same whatever the thread count. The first exception is rethrown.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "plugins/base/field_error.h"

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

template <class MakeWorker, class Fn>
void parallel_for(long count, int threads, MakeWorker make_worker, Fn fn) {
  const int n = static_cast<int>(std::min<long>(resolve_threads(threads), std::max(1L, count)));
  std::atomic<long> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    try {
      auto worker = make_worker();
      for (long i; (i = next.fetch_add(1)) < count;) fn(i, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  if (n == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < n; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace gymsim
