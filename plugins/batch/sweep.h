// Sweeps: one scenario run over a grid or a random sample of parameter values (initial
// conditions, gains, ...), in parallel with one mjData per worker thread.
//
//   run_sweep(scenario, axes) -> one SweepRow per point, in point order
//
// Grid: axes NAME=LO:HI:N (N evenly spaced values, the ends included; NAME is any
// scenario parameter, `initial.qvel.0` for one component), the Cartesian product, the last
// axis varying fastest. Random sample (`samples` M, axes NAME=LO:HI): M points,
// each axis uniform on [LO, HI]; point i draws from its own generator (mt19937_64 seeded
// with seed_seq of the 32-bit words of seed and i, 53-bit doubles), so a point's values
// depend only on the seed and i.
// Every run is independent and deterministic, so the rows do not depend on the thread
// count; a shard i/N takes the i-th of N contiguous blocks of the points, so the shards'
// rows, concatenated in order, are the whole sweep's.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plugins/base/command_doc.h"
#include "plugins/base/progress.h"
#include "plugins/sim/run_status.h"

namespace gymsim {

struct SweepAxis {
  std::string name;
  double lo = 0, hi = 0;
  int n = 0;  // grid values; 0: a range for random samples (NAME=LO:HI)
  double value(int i) const { return n == 1 ? lo : lo + (hi - lo) * i / (n - 1); }
};

// Parses "NAME=LO:HI:N" or "NAME=LO:HI"; throws std::invalid_argument.
SweepAxis parse_axis(const std::string& text);

// sweep: scenario, vary, samples, seed, duration, set, threads, shard, out (the CSV), png
const CommandDoc& sweep_doc();

struct SweepOptions {
  std::vector<SweepAxis> axes;           // at least one
  std::vector<std::string> overrides;    // "name=value" for every run
  long samples = 0;                      // > 0: that many random points instead of the grid
  unsigned long seed = 1;                // of the random points
  int threads = 0;                       // 0: one per core
  int shard_index = 0, shard_count = 1;  // this process's block of the points
  void validate() const;
  long size() const;  // points in the whole sweep (grid or sample)
  // the axis values of point `index`
  std::vector<double> point(long index) const;
};

struct SweepRow {
  long index = 0;                   // position in the whole sweep
  std::vector<double> values;       // one per axis
  std::optional<RunStatus> status;  // none: the run could not start (a design refused there,
                                    // say; the message says why)
  bool converged = false;
  double time_to_converge = -1;  // [s], -1: did not
  double max_abs_u = 0;          // [N m]
  bool singular = false;
  std::string message;
};

// [first, last) of the grid that shard i of N runs
std::pair<long, long> shard_range(long size, int index, int count);

// progress(done, total) is called after each finished run, notify with each run's design news
// (from worker threads, serialised). A run that throws (a design refused at that point, say)
// becomes a row without a status (written "error") and the message; the sweep goes on, unless
// what threw was `interrupt` (polled before every step of every run and of its controller's
// design, on every worker thread, the calling thread among them): that stops the sweep and is
// rethrown.
// Checks every point of the whole sweep (grid or samples) as run_sweep does before its first
// run: throws std::invalid_argument "sweep point i (name=value, ...): why" for the first bad one.
void check_sweep(const std::string& scenario_path, const SweepOptions& options);

std::vector<SweepRow> run_sweep(const std::string& scenario_path, const SweepOptions& options,
                                const std::function<void(long, long)>& progress = {},
                                const Notify& notify = {}, const Interrupt& interrupt = {});

std::string sweep_csv_header(const std::vector<SweepAxis>& axes);
std::string sweep_csv_row(const SweepRow& row);

}  // namespace gymsim
