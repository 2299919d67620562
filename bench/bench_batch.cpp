// Throughput of `lintel batch` (apps/lintel/batch.hpp, docs/batch.md): the wheelchair depth
// pipeline (pipelines/wheelchair_kinect.yaml: depth cloud -> base frame -> doorway.detect)
// over 8 simulated sequences of the default corridor scenario (different noise seeds,
// 24 frames each, 640x480 Kinect depth), in frames per second of wall time:
//   BM_Batch/jobs:1   one item at a time on one thread (the baseline: a plain loop of
//                     `lintel run` over the datasets does the same work)
//   BM_Batch/jobs:2   two items side by side on a task arena of concurrency 2
// Each iteration is a fresh batch (new output folder: no item is skipped), including the
// manifest writes, the atomic renames and the SHA-256 of every results file. The speed-up is
// the ratio of the two frames/s figures. cpu_ms_per_frame is the whole process's CPU time
// (all threads, getrusage) per frame: equal for both means running items side by side adds
// no work, so on an otherwise idle machine the speed-up is bounded only by the cores.
//   ./build/bench_batch --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "apps/lintel/batch.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace {

using namespace lintel;

double process_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}
namespace fs = std::filesystem;

constexpr int kItems = 8;
constexpr int kFrames = 24;

const fs::path& datasets() {
  static const fs::path dir = [] {
    const fs::path root = fs::temp_directory_path() / "lintel-bench-batch" /
                          ("datasets_" + std::to_string(kItems) + "x" + std::to_string(kFrames));
    for (int i = 0; i < kItems; ++i) {
      const fs::path out = root / ("corridor_" + std::to_string(i));
      if (fs::exists(out / "frames.csv")) continue;
      sim::SimOptions options;
      options.frames = kFrames;
      options.seed = static_cast<std::uint64_t>(i + 1);
      sim::simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/default.yaml", out.string(),
                    options);
    }
    return root;
  }();
  return dir;
}

void BM_Batch(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  batch::Options options;
  options.pipeline = std::string(LINTEL_SOURCE_DIR) + "/pipelines/wheelchair_kinect.yaml";
  options.inputs = datasets().string();
  options.jobs = jobs;
  options.version = "bench";
  const fs::path out_root =
      fs::temp_directory_path() / "lintel-bench-batch" / ("out_jobs" + std::to_string(jobs));
  std::size_t frames = 0;
  double cpu_s = 0;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(out_root);
    options.out = out_root.string();
    state.ResumeTiming();
    const double cpu_before = process_cpu_s();
    const batch::Summary summary = batch::run_batch(all_nodes(), options, batch::Hooks{});
    cpu_s += process_cpu_s() - cpu_before;
    if (!summary.all_ok() || summary.ok != kItems) {
      state.SkipWithError("a batch item failed");
      return;
    }
    frames += summary.frames;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(frames));
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = frames ? 1000.0 * cpu_s / static_cast<double>(frames) : 0.0;
}
BENCHMARK(BM_Batch)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
