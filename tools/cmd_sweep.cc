// gymsim sweep: a scenario run over a grid or a random sample of parameters, one CSV row a run.
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <optional>

#include "plugins/base/atomic_file.h"
#include "plugins/base/exit_status.h"
#include "plugins/base/field_error.h"
#include "plugins/base/progress.h"
#include "plugins/base/text.h"
#include "plugins/batch/mpi_sweep.h"
#include "plugins/batch/sweep.h"
#include "plugins/sim/parallel.h"
#include "tools/commands.h"

namespace gymsim::tools {
namespace {

struct Args {
  std::string scenario, out, shard, png;
  std::vector<std::string> vary;
  std::optional<double> duration;
  SweepOptions options;  // threads, samples, seed, overrides (--set)
};

// digits within 64 bits (CLI11 alone would read -1 as 2^64 - 1)
CLI::Validator seed_check() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        errno = 0;
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos &&
            (std::strtoull(text.c_str(), nullptr, 10), errno != ERANGE))
          return "";
        return text + " is not a seed: a whole number from 0 to " +
               std::to_string(std::numeric_limits<unsigned long>::max());
      },
      "");
}

// --shard I/N into the options; an error shows it as typed
void parse_shard(const std::string& text, SweepOptions& options) {
  const FieldError bad("shard", text + ": expected I/N, whole numbers with 0 <= I < N");
  const std::vector<std::string> p = split(text, '/');
  if (p.size() != 2) throw bad;
  double i = 0, n = 0;
  try {
    i = parse_number(p[0]);
    n = parse_number(p[1]);
  } catch (const std::invalid_argument&) {
    throw bad;
  }
  if (i != std::floor(i) || n != std::floor(n) || !(i >= 0 && i < n) ||
      n > std::numeric_limits<int>::max())
    throw bad;
  options.shard_index = static_cast<int>(i);
  options.shard_count = static_cast<int>(n);
}

// the options from the arguments; under mpirun each rank runs its block of the points
SweepOptions sweep_options(const Args& args, const MpiSession& mpi) {
  SweepOptions options = args.options;
  for (const std::string& v : args.vary) options.axes.push_back(parse_axis(v));
  if (args.duration) options.overrides.push_back(fmt::format("run.duration={}", *args.duration));
  if (!args.shard.empty()) parse_shard(args.shard, options);
  if (mpi.active()) {
    if (!args.shard.empty()) throw std::invalid_argument("--shard and mpirun do not go together");
    options.shard_index = mpi.rank();
    options.shard_count = mpi.size();
  }
  options.validate();
  return options;
}

// "sweep: 12/81 runs, 30 s elapsed, ~170 s left" every couple of seconds, and at the end
std::function<void(long, long)> sweep_progress() {
  const auto start = std::chrono::steady_clock::now();
  auto clock = std::make_shared<ProgressClock>();
  return [start, clock](long done, long total) {
    if (done < total && !clock->due()) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    progress_line(
        fmt::format("sweep: {}/{} runs, {:.0f} s elapsed, ~{:.0f} s left", done, total, elapsed,
                    elapsed / static_cast<double>(done) * static_cast<double>(total - done)));
  };
}

int run_sweep_command(const Args& args) {
  const MpiSession mpi;
  check_distinct_files(
      {{"-o", args.out}, {"--png", args.png}, {"the scenario", args.scenario, false}});
  const SweepOptions options = sweep_options(args, mpi);
  check_sweep(args.scenario, options);  // every point before a line is printed
  if (!args.png.empty() && options.axes.size() > 2)
    throw std::invalid_argument(fmt::format(
        "--png draws the basin of one or two --vary quantities, not {}", options.axes.size()));
  probe_output(args.png);
  std::unique_ptr<AtomicFile> out;
  if (mpi.rank() == 0) out = std::make_unique<AtomicFile>(args.out);
  const auto [first, last] = shard_range(options.size(), options.shard_index, options.shard_count);
  const std::string points =
      options.samples > 0 ? fmt::format("{} random points, seed {}", options.size(), options.seed)
                          : fmt::format("grid of {}", options.size());
  const std::string rank = mpi.active() ? fmt::format(" [rank {}/{}]", mpi.rank(), mpi.size()) : "";
  progress_header(fmt::format("sweep{}: {}, {} runs ({}, shard {}/{}), {} thread(s), out {}", rank,
                              args.scenario, last - first, points, options.shard_index,
                              options.shard_count, resolve_threads(options.threads), args.out));
  const std::vector<SweepRow> rows =
      run_sweep(args.scenario, options, sweep_progress(), notes_to_stderr());
  progress_done();
  std::string text;
  for (const SweepRow& r : rows) text += sweep_csv_row(r);
  text = mpi.gather(text);
  if (mpi.rank() != 0) return kExitOk;
  out->write(sweep_csv_header(options.axes) + text);
  out->commit();
  if (!args.png.empty())
    run_figure_script(shipped_path("tools/plot_analysis.py"),
                      {"basin", args.out, "-o", args.png, "--quiet"});
  const long runs = std::count(text.begin(), text.end(), '\n');
  std::printf("{\"runs\": %ld, \"ranks\": %d, \"output\": \"%s\"}\n", runs, mpi.size(),
              args.out.c_str());
  return kExitOk;
}

}  // namespace

Command add_sweep(CLI::App& app) {
  auto args = std::make_shared<Args>();
  SweepOptions& o = args->options;
  const CommandDoc& doc = sweep_doc();
  CLI::App* c = app.add_subcommand(doc.name, doc.description);
  c->add_option("scenario", args->scenario, doc["scenario"])->required();
  c->add_option("--vary", args->vary,
                doc["vary"] + ": NAME=LO:HI:N, or with --samples NAME=LO:HI (repeatable)")
      ->required();
  c->add_option("--samples", o.samples, doc["samples"]);
  c->add_option("--seed", o.seed, doc["seed"])->check(seed_check())->capture_default_str();
  c->add_option("--duration", args->duration, doc["duration"]);
  c->add_option("--set", o.overrides, doc["set"] + ", as name=value (repeatable)");
  c->add_option("--threads", o.threads, doc["threads"])->capture_default_str();
  c->add_option("--shard", args->shard, doc["shard"] + ", as I/N");
  c->add_option("-o,--output", args->out, doc["out"])->required();
  c->add_option("--png", args->png, doc["png"]);
  return {[args] { return run_sweep_command(*args); }, ScenarioArgs::flags()};
}

}  // namespace gymsim::tools
