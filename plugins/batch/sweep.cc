#include "plugins/batch/sweep.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdint>
#include <mutex>
#include <random>
#include <stdexcept>

#include "plugins/base/field_error.h"
#include "plugins/base/text.h"
#include "plugins/scenario/scenario.h"
#include "plugins/scenario/scenario_run.h"
#include "plugins/sim/parallel.h"

namespace gymsim {

SweepAxis parse_axis(const std::string& text) {
  const auto eq = text.find('=');
  const std::string usage =
      "expects NAME=LO:HI:N (grid) or NAME=LO:HI (random samples), got '" + text + "'";
  if (eq == std::string::npos || eq == 0) throw FieldError("vary", usage);
  const std::vector<std::string> parts = split(text.substr(eq + 1), ':');
  if (parts.size() != 2 && parts.size() != 3) throw FieldError("vary", usage);
  SweepAxis a;
  a.name = trim(text.substr(0, eq));
  const auto number = [&](const std::string& part) {
    try {
      return parse_number(part);
    } catch (const std::invalid_argument& e) {
      throw FieldError("vary", a.name + ": " + e.what());
    }
  };
  a.lo = number(parts[0]);
  a.hi = number(parts[1]);
  if (parts.size() == 3) {
    const double n = number(parts[2]);
    if (n < 1 || n != static_cast<int>(n) || n > 1e6) {
      throw FieldError("vary", a.name + ": N must be a whole number from 1 to 1e6");
    }
    a.n = static_cast<int>(n);
  }
  return a;
}

void SweepOptions::validate() const {
  if (axes.empty()) throw FieldError("vary", "is needed at least once: NAME=LO:HI:N");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count) {
    throw FieldError("shard", fmt::format("{}/{}: need 0 <= I < N", shard_index, shard_count));
  }
  check_threads(threads);
  if (samples < 0 || samples > 100'000'000)
    throw FieldError("samples", "must be from 1 to 1e8 (0: the grid)");
  for (const SweepAxis& a : axes) {
    if (samples > 0 && a.n != 0) {
      throw FieldError("vary", a.name +
                                   ": with `samples` give NAME=LO:HI (no :N, the "
                                   "points are random)");
    }
    if (samples == 0 && a.n == 0)
      throw FieldError("vary", a.name + ": NAME=LO:HI needs `samples` M");
  }
  if (samples == 0) {
    double size = 1;
    for (const SweepAxis& a : axes) size *= a.n;
    if (size > 1e8) throw std::invalid_argument("sweep: the grid has more than 1e8 points");
  }
}

long SweepOptions::size() const {
  if (samples > 0) return samples;
  long size = 1;
  for (const SweepAxis& a : axes) size *= a.n;
  return size;
}

std::vector<double> SweepOptions::point(long index) const {
  std::vector<double> values(axes.size());
  if (samples > 0) {
    const auto word = [](unsigned long long x, int k) {
      return static_cast<std::uint32_t>(x >> (32 * k));
    };
    const unsigned long long sd = seed, ix = static_cast<unsigned long long>(index);
    std::seed_seq seq{word(sd, 0), word(sd, 1), word(ix, 0), word(ix, 1)};  // 32-bit words
    std::mt19937_64 gen(seq);
    for (size_t a = 0; a < axes.size(); ++a) {
      const double u = static_cast<double>(gen() >> 11) * 0x1p-53;  // [0, 1), 53 bits
      // (lo + (hi - lo) u may round to hi itself when |hi| >> hi - lo: the range is closed)
      values[a] = axes[a].lo + (axes[a].hi - axes[a].lo) * u;
    }
    return values;
  }
  long rest = index;
  for (size_t a = axes.size(); a-- > 0;) {  // the last axis varies fastest
    values[a] = axes[a].value(static_cast<int>(rest % axes[a].n));
    rest /= axes[a].n;
  }
  return values;
}

std::pair<long, long> shard_range(long size, int index, int count) {
  return {size * index / count, size * (index + 1) / count};
}

namespace {

// "name=value" for each axis at one point
std::vector<std::string> point_overrides(const SweepOptions& options,
                                         const std::vector<double>& values) {
  std::vector<std::string> sets;
  for (size_t a = 0; a < options.axes.size(); ++a)
    sets.push_back(fmt::format("{}={}", options.axes[a].name, values[a]));
  return sets;
}

// every point of the whole grid (or every sample) must be a valid scenario before any run:
// its parameters, the section and the run settings (a controller's design is checked per run)
void check_every_point(const Scenario& base, const SweepOptions& options) {
  Scenario check = base.copy();
  for (long i = 0; i < options.size(); ++i) {
    const std::vector<std::string> sets = point_overrides(options, options.point(i));
    check.params = base.params;
    try {
      apply_overrides(check, sets);
      check.settings();
    } catch (const std::exception& e) {
      throw std::invalid_argument(
          fmt::format("sweep point {} ({}): {}", i, fmt::join(sets, ", "), e.what()));
    }
  }
}

}  // namespace

void check_sweep(const std::string& scenario_path, const SweepOptions& options) {
  options.validate();
  check_every_point(load_scenario(scenario_path, options.overrides), options);
}

std::vector<SweepRow> run_sweep(const std::string& scenario_path, const SweepOptions& options,
                                const std::function<void(long, long)>& progress,
                                const Notify& notify, const Interrupt& interrupt) {
  options.validate();
  // parse the scenario once; check every axis name before any work
  const Scenario base = load_scenario(scenario_path, options.overrides);
  check_every_point(base, options);
  const auto [first, last] = shard_range(options.size(), options.shard_index, options.shard_count);
  std::vector<SweepRow> rows(static_cast<size_t>(last - first));
  std::mutex progress_mutex, notify_mutex;
  const Notify serialised = [&](const std::string& line) {
    if (!notify) return;
    std::lock_guard<std::mutex> lock(notify_mutex);
    notify(line);
  };
  long done = 0;
  parallel_for(
      last - first, options.threads, [] { return 0; },
      [&](long i, int&) {
        SweepRow& row = rows[static_cast<size_t>(i)];
        row.index = first + i;
        row.values = options.point(row.index);
        const std::vector<std::string> sets = point_overrides(options, row.values);
        try {
          Scenario scenario = base.copy();
          apply_overrides(scenario, sets);
          Controller controller = make_controller(scenario, serialised, interrupt);
          const RunResult r =
              run_scenario(scenario, controller, {}, {}, {std::nullopt, true, interrupt});
          row.status = r.status;
          row.converged = r.converged;
          row.time_to_converge = r.t_converged;
          row.max_abs_u = r.max_abs_u;
          row.singular = r.singular;
          row.message = r.message;
        } catch (const std::exception& e) {  // Interrupted is none: it stops the sweep
          row.status.reset();
          row.message = e.what();
        }
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(++done, last - first);
        }
      },
      interrupt);
  return rows;
}

std::string sweep_csv_header(const std::vector<SweepAxis>& axes) {
  std::string h = "index";
  for (const SweepAxis& a : axes) h += "," + a.name;
  return h + ",status,converged,time_to_converge,max_abs_u,singular,message\n";
}

std::string sweep_csv_row(const SweepRow& r) {
  std::string line = fmt::format("{}", r.index);
  for (double v : r.values) line += fmt::format(",{}", v);
  std::string message = r.message;
  for (char& c : message) {
    if (c == '"' || c == '\n') c = '\'';
  }
  line += fmt::format(",{},{},{},{},{},\"{}\"\n", r.status ? to_string(*r.status) : "error",
                      r.converged ? 1 : 0,
                      r.time_to_converge >= 0 ? fmt::format("{}", r.time_to_converge) : "",
                      r.max_abs_u, r.singular ? 1 : 0, message);
  return line;
}

const CommandDoc& sweep_doc() {
  static const CommandDoc doc{
      "sweep",
      "run a scenario over a grid or a random sample of parameters; one row per run",
      {{"scenario", "the scenario MJCF file"},
       {"vary",
        "the parameters varied, each over LO..HI: N values of a grid, or uniform on [LO, "
        "HI] for the random points of samples"},
       {"samples", "run M random points instead of the grid"},
       {"seed", "seed of the random points, 0 to 2^64 - 1"},
       {"duration", "simulated time of each run [s] (the parameter run.duration)"},
       {"set", "parameters to override for every run, each a name and its value"},
       {"threads", fmt::format("worker threads, at most {} (0: one per core)", max_threads())},
       {"shard", "run only block I of N of the points"},
       {"out", "the CSV file, one row per run"},
       {"png", "also draw the basin of attraction (of one or two varied parameters) to this PNG"}}};
  return doc;
}

}  // namespace gymsim
