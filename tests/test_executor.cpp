// Execution on the TBB flow graph: results, ordering, back-pressure, error policies,
// joins and determinism across thread counts.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <thread>

#include "graph/probe.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

graph::Plan plan_of(const TempDir& dir, const std::string& yaml) {
  auto loaded = load_text(dir, yaml);
  if (!loaded.plan) throw std::runtime_error(loaded.diagnostics.format());
  return *loaded.plan;
}

std::vector<std::uint64_t> iota_seqs(std::uint64_t n) {
  std::vector<std::uint64_t> v(n);
  std::iota(v.begin(), v.end(), 0);
  return v;
}

TEST(Executor, ChainComputesEveryFrame) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(source: {type: probe.counter, params: {count: 50}}
nodes:
  - {id: add, type: probe.add, params: {constant: 1}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: chain}, inputs: {value: add.value}}
)");
  const auto report = run_plan(plan);
  EXPECT_TRUE(report.ok());
  EXPECT_EQ(report.frames, 50u);
  const auto run = graph::collected("chain");
  EXPECT_EQ(run.seqs, iota_seqs(50));
  for (std::size_t i = 0; i < run.values.size(); ++i)
    EXPECT_EQ(run.values[i], static_cast<int>(i) + 1);
  EXPECT_TRUE(run.finished && run.complete);
}

TEST(Executor, SerialNodesAndSinksSeeFramesInOrderAfterReordering) {
  TempDir dir;
  // probe.slow with reorder sleeps 4x,3x,2x,1x on frames 0..3 of each group of four, so
  // later frames leave it first; probe.never_concurrent throws if frames arrive out of
  // order or on two threads at once.
  const auto plan = plan_of(dir, R"(max_in_flight: 8
source: {type: probe.counter, params: {count: 48}}
nodes:
  - {id: shuffle, type: probe.slow, params: {delay_us: 1500, reorder: true}, inputs: {value: source.value}}
  - {id: serial, type: probe.never_concurrent, params: {delay_us: 200}, inputs: {value: shuffle.value}}
  - {id: sink, type: probe.collect, params: {name: ordered}, inputs: {value: serial.value}}
)");
  graph::RunOptions options;
  options.threads = 2;
  const auto report = run_plan(plan, options);
  for (const auto& f : report.failures)
    ADD_FAILURE() << f.node << " frame " << f.seq << ": " << f.message;
  EXPECT_TRUE(report.ok());
  EXPECT_EQ(graph::collected("ordered").seqs, iota_seqs(48));
}

TEST(Executor, FramesInFlightNeverExceedTheLimitAndMemoryStaysBounded) {
  TempDir dir;
  // 10,000 frames of 256 KiB payloads: 2.5 GB if nothing were released.
  const auto plan = plan_of(dir, R"(max_in_flight: 4
source: {type: probe.counter, params: {count: 10000}}
nodes:
  - {id: heavy, type: probe.payload, params: {bytes: 262144}, inputs: {value: source.value}}
  - {id: relay, type: probe.add, inputs: {value: heavy.value}}
  - {id: serial, type: probe.never_concurrent, params: {delay_us: 0}, inputs: {value: heavy.value}}
  - {id: sink, type: probe.collect, params: {name: bounded}, inputs: {value: serial.value}}
  - {id: sink2, type: probe.collect, params: {name: bounded_relay}, inputs: {value: relay.value}}
)");
  graph::reset_peak_payloads();
  graph::RunOptions options;
  options.threads = 2;
  const auto report = run_plan(plan, options);
  EXPECT_TRUE(report.ok());
  EXPECT_EQ(report.frames, 10000u);
  EXPECT_LE(report.peak_in_flight, 4u);
  EXPECT_GE(report.peak_in_flight, 1u);
  // A payload lives while its frame is in flight; one more may still be on its way out
  // of the last node when the limiter admits the next frame.
  EXPECT_LE(graph::peak_payloads(), 5);
  EXPECT_EQ(graph::live_payloads(), 0);
  EXPECT_EQ(graph::collected("bounded").seqs.size(), 10000u);
}

TEST(Executor, SkipPolicyMarksFramesFailedAndGoesOn) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(on_error: skip
source: {type: probe.counter, params: {count: 10}}
nodes:
  - {id: boom, type: probe.throw_after, params: {after: 6}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: skip}, inputs: {value: boom.value}}
)");
  const auto report = run_plan(plan);
  EXPECT_FALSE(report.aborted);
  EXPECT_EQ(report.frames, 10u);
  EXPECT_EQ(report.failed_frames, 4u);
  ASSERT_EQ(report.failures.size(), 4u);
  for (const auto& f : report.failures) {
    EXPECT_EQ(f.node, "boom");
    EXPECT_GE(f.seq, 6u);
    EXPECT_EQ(f.message, "probe failure on frame " + std::to_string(f.seq));
  }
  const auto run = graph::collected("skip");
  EXPECT_EQ(run.seqs, iota_seqs(6));
  EXPECT_EQ(run.failed_seqs, (std::vector<std::uint64_t>{6, 7, 8, 9}));
  EXPECT_TRUE(run.complete);
}

TEST(Executor, AbortPolicyStopsTheSourceAndSinksAreNotCommitted) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(on_error: abort
max_in_flight: 2
source: {type: probe.counter, params: {count: 100000}}
nodes:
  - {id: boom, type: probe.throw_after, params: {after: 3}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: abort}, inputs: {value: boom.value}}
)");
  const auto report = run_plan(plan);
  EXPECT_TRUE(report.aborted);
  EXPECT_FALSE(report.ok());
  ASSERT_GE(report.failures.size(), 1u);
  // Frame 4 may fail before frame 3 (both in flight); frame 3 still runs and becomes the
  // failure that stops the run, and nothing after the in-flight window is run.
  std::uint64_t first_failed = report.failures.front().seq;
  for (const auto& f : report.failures) {
    first_failed = std::min(first_failed, f.seq);
    EXPECT_LT(f.seq, 3u + 2u);
  }
  EXPECT_EQ(first_failed, 3u);
  EXPECT_LT(report.frames, 10u);  // the source stopped within max_in_flight of the failure
  const auto run = graph::collected("abort");
  EXPECT_TRUE(run.finished);
  EXPECT_FALSE(run.complete);
  // Every frame before the first failure is processed; everything after it is discarded.
  EXPECT_EQ(run.seqs, iota_seqs(3));
}

TEST(Executor, RequestStopDrainsAndReportsAnIncompleteRun) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(source: {type: probe.counter, params: {count: 1000000}}
nodes:
  - {id: slow, type: probe.slow, params: {delay_us: 200}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: stopped}, inputs: {value: slow.value}}
)");
  graph::Executor executor(plan, {});
  std::thread stopper([&executor] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    executor.request_stop();  // what lintel's SIGINT handler calls
  });
  const auto report = executor.run();
  stopper.join();
  EXPECT_TRUE(report.interrupted);
  EXPECT_FALSE(report.complete());
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(report.failed_frames, 0u);
  const auto run = graph::collected("stopped");
  EXPECT_GT(run.seqs.size(), 0u);
  EXPECT_LT(run.seqs.size(), 1000000u);
  EXPECT_EQ(run.seqs, iota_seqs(run.seqs.size()));  // every admitted frame finished, in order
  EXPECT_TRUE(run.finished);
  EXPECT_FALSE(run.complete);  // sinks are told not to commit
}

TEST(Executor, FanOutAndJoinMatchFramesAndAreDeterministicAcrossThreadCounts) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(source: {type: probe.counter, params: {count: 200}}
nodes:
  - {id: plus_one, type: probe.add, params: {constant: 1}, inputs: {value: source.value}}
  - {id: shuffled, type: probe.slow, params: {delay_us: 100, reorder: true}, inputs: {value: source.value}}
  - {id: both, type: probe.add, inputs: {value: plus_one.value, b: shuffled.value}}
  - {id: sink, type: probe.collect, params: {name: join}, inputs: {value: both.value}}
)");
  std::vector<std::vector<std::int64_t>> results;
  for (int threads : {1, 2}) {
    graph::RunOptions options;
    options.threads = threads;
    EXPECT_TRUE(run_plan(plan, options).ok());
    results.push_back(graph::collected("join").values);
  }
  ASSERT_EQ(results[0].size(), 200u);
  EXPECT_EQ(results[0], results[1]);
  for (std::size_t i = 0; i < 200; ++i)
    EXPECT_EQ(results[0][i], 2 * static_cast<std::int64_t>(i) + 1);
}

TEST(Executor, TenThousandNodeChainValidatesAndRuns) {
  TempDir dir;
  std::string yaml = "source: {type: probe.counter, params: {count: 5}}\nnodes:\n";
  std::string previous = "source";
  for (int i = 0; i < 10000; ++i) {
    std::string id = "n";
    id += std::to_string(i);
    yaml += "  - {id: ";
    yaml += id;
    yaml += ", type: probe.add, params: {constant: 1}, inputs: {value: ";
    yaml += previous;
    yaml += ".value}}\n";
    previous = id;
  }
  yaml += "  - {id: sink, type: probe.collect, params: {name: long_chain}, inputs: {value: ";
  yaml += previous;
  yaml += ".value}}\n";
  const auto plan = plan_of(dir, yaml);
  EXPECT_EQ(plan.nodes.size(), 10002u);
  EXPECT_TRUE(run_plan(plan).ok());
  EXPECT_EQ(graph::collected("long_chain").values,
            (std::vector<std::int64_t>{10000, 10001, 10002, 10003, 10004}));
}

TEST(Executor, ProfileCountsEveryNodeCall) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(source: {type: probe.counter, params: {count: 30}}
nodes:
  - {id: slow, type: probe.slow, params: {delay_us: 1000}, inputs: {value: source.value}}
  - {id: sink, type: probe.collect, params: {name: profile}, inputs: {value: slow.value}}
)");
  graph::RunOptions options;
  options.profile = true;
  const auto report = run_plan(plan, options);
  ASSERT_EQ(report.profile.size(), 3u);
  const auto& slow = report.profile[1];
  EXPECT_EQ(slow.id, "slow");
  EXPECT_EQ(slow.count, 30u);
  // sleep_for never returns early; 1 ms is a floor for every sample.
  EXPECT_GE(slow.p50_ms, 1.0);
  EXPECT_LE(slow.p50_ms, slow.p95_ms);
  EXPECT_LE(slow.p95_ms, slow.max_ms);
}

TEST(Executor, ProgressIsReportedAtTheEnd) {
  TempDir dir;
  const auto plan = plan_of(dir, R"(source: {type: probe.counter, params: {count: 5}}
nodes:
  - {id: sink, type: probe.collect, params: {name: progress}, inputs: {value: source.value}}
)");
  graph::RunOptions options;
  std::vector<graph::Progress> seen;
  options.on_progress = [&](const graph::Progress& p) { seen.push_back(p); };
  run_plan(plan, options);
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back().done, 5u);
  ASSERT_TRUE(seen.back().total);
  EXPECT_EQ(*seen.back().total, 5u);
}

}  // namespace
}  // namespace lintel::testing
