// The 2D image stage of the DRC poster (section A) on one 640x480 image (the left camera of the
// first frame of sim/scenarios/stereo_close_range.yaml), single-threaded (cv::setNumThreads(1)):
//   BM_ImageStage          the functions behind the nodes (nodes/image/image_ops.hpp):
//                          equalize -> bilateral -> canny (automatic) -> hough_lines (merged)
//                          -> door_pairs (top edge, scores, NMS)
//   BM_ImageStageNodes     the same five nodes through graph::NodeHarness (node overhead)
//   BM_OpenCvBaseline      the straightforward OpenCV script of the same steps: cv::equalizeHist,
//                          cv::bilateralFilter, cv::Canny (fixed 50/150), cv::HoughLinesP,
//                          angle filter and a naive O(n^2) pairing of vertical segments
//   BM_Bilateral/D         cv::bilateralFilter alone at diameter D (the expensive step)
//   ./build/bench_image --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md, docs/image.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/image_baseline.hpp"
#include "graph/testing.hpp"
#include "nodes/image/image_ops.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace {

using namespace lintel;

const cv::Mat& input() {
  static const cv::Mat image = [] {
    const auto dir = std::filesystem::temp_directory_path() / "lintel-bench-image";
    sim::SimOptions options;
    options.frames = 1;
    sim::simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/stereo_close_range.yaml",
                  dir.string(), options);
    cv::Mat bgr = cv::imread((dir / "left" / "000000.png").string(), cv::IMREAD_COLOR);
    if (bgr.empty()) std::abort();
    if (bgr.size() != cv::Size(640, 480)) cv::resize(bgr, bgr, cv::Size(640, 480));
    return bgr;
  }();
  return image;
}

Boxes lintel_stage(const cv::Mat& bgr) {
  const cv::Mat grey = image::equalize(bgr, {});
  const cv::Mat smooth = image::bilateral(grey, {});
  const cv::Mat edges = image::canny(smooth, {});
  const image::HoughResult lines = image::hough_lines(edges, {});
  return image::door_pairs(lines.vertical, lines.horizontal, bgr.cols, bgr.rows, {}).boxes;
}

void report(benchmark::State& state) {
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ImageStage(benchmark::State& state) {
  const cv::Mat& bgr = input();
  for (auto _ : state) benchmark::DoNotOptimize(lintel_stage(bgr));
  report(state);
}
BENCHMARK(BM_ImageStage)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ImageStageNodes(benchmark::State& state) {
  graph::NodeHarness equalize(all_nodes(), "image.equalize");
  graph::NodeHarness smooth(all_nodes(), "image.bilateral");
  graph::NodeHarness edges(all_nodes(), "image.canny");
  graph::NodeHarness lines(all_nodes(), "image.hough_lines");
  graph::NodeHarness pairs(all_nodes(), "image.door_pairs");
  const auto image = std::make_shared<const Image>(Image{input()});
  for (auto _ : state) {
    equalize.feed("image", image).run();
    smooth.feed("image", equalize.output<Image>("image")).run();
    edges.feed("image", smooth.output<Image>("image")).run();
    lines.feed("edges", edges.output<Image>("edges")).run();
    pairs.feed("vertical", lines.output<Segments2D>("vertical"))
        .feed("horizontal", lines.output<Segments2D>("horizontal"))
        .feed("image", image)
        .run();
    benchmark::DoNotOptimize(pairs.output<Boxes>("boxes"));
  }
  report(state);
}
BENCHMARK(BM_ImageStageNodes)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvBaseline(benchmark::State& state) {
  const cv::Mat& bgr = input();
  for (auto _ : state) benchmark::DoNotOptimize(bench::opencv_baseline(bgr));
  report(state);
}
BENCHMARK(BM_OpenCvBaseline)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Bilateral(benchmark::State& state) {
  const cv::Mat grey = image::equalize(input(), {});
  const image::BilateralParams params{.diameter_px = static_cast<int>(state.range(0)),
                                      .sigma_color = 40,
                                      .sigma_space_px = 0.6 * static_cast<double>(state.range(0))};
  for (auto _ : state) benchmark::DoNotOptimize(image::bilateral(grey, params));
  report(state);
}
BENCHMARK(BM_Bilateral)->Arg(5)->Arg(7)->Arg(9)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  cv::setNumThreads(1);
  const cv::Mat& bgr = input();
  std::fprintf(stderr, "image %d x %d; lintel stage: %zu door boxes, OpenCV baseline: %zu pairs\n",
               bgr.cols, bgr.rows, lintel_stage(bgr).size(), bench::opencv_baseline(bgr).size());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
