// Sweeps: the rows do not depend on the thread count, and shards add up to the whole; an
// interrupt stops them, and the thread pool under them polls it while the caller waits.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "plugins/batch/sweep.h"
#include "plugins/sim/parallel.h"
#include "tests/support/test_support.h"

namespace gymsim {
namespace {

std::string csv(const std::vector<SweepAxis>& axes, const std::vector<SweepRow>& rows,
                bool header = true) {
  std::string text = header ? sweep_csv_header(axes) : "";
  for (const SweepRow& r : rows) text += sweep_csv_row(r);
  return text;
}

SweepOptions options() {
  SweepOptions o;
  o.axes = {parse_axis("initial.qvel.1=-0.4:-0.2:3"), parse_axis("initial.qvel.2=4.3:4.5:2")};
  o.overrides = {"run.duration=15", "initial.qpos=-3.141592653589793,0,0", "initial.qvel.0=7.483"};
  return o;
}

const std::string kScenario = testing::model_path("scenarios/ddfc-grm1-case1.xml");

TEST(Sweep, SameRowsWithOneAndTwoThreads) {
  SweepOptions one = options(), two = options();
  one.threads = 1;
  two.threads = 2;
  const auto a = run_sweep(kScenario, one);
  const auto b = run_sweep(kScenario, two);
  ASSERT_EQ(a.size(), 6u);
  EXPECT_EQ(csv(one.axes, a), csv(two.axes, b));
  // grid order: the last axis varies fastest
  EXPECT_DOUBLE_EQ(a[1].values[0], -0.4);
  EXPECT_DOUBLE_EQ(a[1].values[1], 4.5);
  EXPECT_DOUBLE_EQ(a[2].values[0], -0.3);
  for (const SweepRow& r : a) EXPECT_EQ(r.status, RunStatus::ok) << r.message;
}

// An interrupt stops the whole sweep on every thread and comes out as itself, not as rows of
// errors; the runs polled it before every step
TEST(Sweep, AnInterruptStopsEveryThreadAndIsRethrown) {
  SweepOptions o = options();
  o.threads = 2;
  testing::InterruptAfter stop(20000);  // the 6 designs and runs would poll ~170000 times
  EXPECT_THROW(run_sweep(kScenario, o, {}, {}, stop.interrupt()), Interrupted);
  // at most 7 threads poll: the sweep's 2, one more for each design's linearization, and the
  // 3 callers that wait for the others
  EXPECT_LE(stop.polls(), 20000 + 7);
}

// The calling thread, its own indices done, polls the interrupt while another thread works: an
// index whose work polls only a stop flag (as a SignalWatch's worker threads do) ends when the
// caller's poll raises it, not after its 10 s.
TEST(ParallelFor, TheWaitingCallerPollsTheInterrupt) {
  using Clock = std::chrono::steady_clock;
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> stop{false}, working{false};
  std::atomic<int> caller_polls{0};
  const Interrupt interrupt = [&] {
    if (std::this_thread::get_id() == caller && ++caller_polls == 3) stop = true;
    if (stop) throw Interrupted();
  };
  bool ended_by_stop = false;
  const Clock::time_point start = Clock::now();
  const auto within_10_s = [&] { return Clock::now() - start < std::chrono::seconds(10); };
  // two indices: the other thread's works until stopped; the caller's ends once that one works
  EXPECT_THROW(parallel_for(
                   2, 2, [] { return 0; },
                   [&](long, int&) {
                     const bool mine = std::this_thread::get_id() == caller;
                     if (!mine) working = true;
                     while (within_10_s() && (mine ? !working : !stop))
                       std::this_thread::sleep_for(std::chrono::milliseconds(1));
                     if (stop) {
                       ended_by_stop = true;
                       throw Interrupted();
                     }
                   },
                   interrupt),
               Interrupted);
  EXPECT_EQ(caller_polls.load(), 3);  // polled while waiting, and not again once it threw
  EXPECT_TRUE(ended_by_stop);
}

TEST(Sweep, ShardsConcatenateToTheWholeSweep) {
  SweepOptions whole = options();
  const std::string all = csv(whole.axes, run_sweep(kScenario, whole));
  std::string parts = sweep_csv_header(whole.axes);
  for (int i = 0; i < 4; ++i) {  // 6 runs in 4 shards: blocks of 1 or 2
    SweepOptions shard = options();
    shard.shard_index = i;
    shard.shard_count = 4;
    parts += csv(shard.axes, run_sweep(kScenario, shard), false);
  }
  EXPECT_EQ(parts, all);
}

// A random sample: each point's values come from the seed and its index only, so threads and
// shards change nothing; the values lie in [LO, HI] and another seed gives other points.
TEST(Sweep, RandomSamplesAreReproducibleAndShardable) {
  auto sampled = [](unsigned long seed) {
    SweepOptions o = options();
    o.axes = {parse_axis("initial.qvel.1=-0.5:-0.1"), parse_axis("initial.qvel.2=4.2:4.6")};
    o.samples = 5;
    o.seed = seed;
    return o;
  };
  SweepOptions one = sampled(7), two = sampled(7);
  one.threads = 1;
  two.threads = 2;
  const std::vector<SweepRow> a = run_sweep(kScenario, one);
  const std::string all = csv(one.axes, a);
  EXPECT_EQ(all, csv(two.axes, run_sweep(kScenario, two)));
  std::string parts = sweep_csv_header(one.axes);
  for (int i = 0; i < 3; ++i) {
    SweepOptions shard = sampled(7);
    shard.shard_index = i;
    shard.shard_count = 3;
    parts += csv(shard.axes, run_sweep(kScenario, shard), false);
  }
  EXPECT_EQ(parts, all);
  ASSERT_EQ(a.size(), 5u);
  for (const SweepRow& r : a) {
    EXPECT_EQ(r.status, RunStatus::ok) << r.message;
    EXPECT_GE(r.values[0], -0.5);
    EXPECT_LE(r.values[0], -0.1);
    EXPECT_GE(r.values[1], 4.2);
    EXPECT_LE(r.values[1], 4.6);
  }
  EXPECT_NE(a[0].values[0], a[1].values[0]);  // points differ from one another
  const SweepOptions other = sampled(8);
  EXPECT_NE(other.point(0), one.point(0));  // and from seed to seed
  // a range needs --samples; a grid axis is refused with it
  SweepOptions bad = sampled(7);
  bad.samples = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = options();
  bad.samples = 3;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Sweep, BadAxesAndNamesAreRefusedBeforeAnyRun) {
  EXPECT_THROW(parse_axis("initial.qvel.1=1"), std::invalid_argument);
  EXPECT_THROW(parse_axis("initial.qvel.1=1:2:3:4"), std::invalid_argument);
  EXPECT_THROW(parse_axis("=1:2:3"), std::invalid_argument);
  EXPECT_THROW(parse_axis("x=1:2:0"), std::invalid_argument);
  EXPECT_THROW(parse_axis("x=1:nan:3"), std::invalid_argument);
  SweepOptions o = options();
  o.axes.push_back(parse_axis("no.such=0:1:2"));
  EXPECT_THROW(run_sweep(kScenario, o), std::invalid_argument);
  o = options();
  o.shard_index = 2;
  o.shard_count = 2;
  EXPECT_THROW(run_sweep(kScenario, o), std::invalid_argument);
}

}  // namespace
}  // namespace gymsim
