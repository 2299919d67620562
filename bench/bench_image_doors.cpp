// pipelines/image_doors.yaml on one 1920x1440 photo (1440 rows x 1920 columns, 2.8 MP), the
// same photo repeated: DoorDetect dev's DOR_S3_19.JPG (4608x3456) shrunk with INTER_AREA, or,
// without that data, the simulated stereo_close_range left image enlarged to that size.
//   BM_Pipeline/L/T        the whole pipeline through graph::Executor over a folder of 24
//                          copies of the photo (JPEG q95): decoding, every node, the results
//                          sink -- what `lintel run` does. L = working_long_side_px (640, or 0:
//                          the chain at the photo's own size, as before the working resolution),
//                          T = worker threads (0: all cores). Counter fps = photos per second.
//   BM_Stage               the functions behind the nodes on the decoded photo, one thread:
//                          resize (INTER_AREA) -> equalize -> bilateral -> canny -> hough_lines
//                          (LSD) -> door_pairs (near-identical pairs averaged) -> box mapping
//                          back to the photo, as in pipelines/image_doors.yaml
//   BM_StageFullSize       the same chain without the resize (the chain at 1920x1440)
//   BM_OpenCvBaseline      the straightforward OpenCV script (bench/image_baseline.hpp) on
//                          the 1920x1440 photo, one thread
//   ./build/bench_image_doors --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md, docs/image.md.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench/image_baseline.hpp"
#include "graph/executor.hpp"
#include "graph/pipeline.hpp"
#include "graph/registry.hpp"
#include "graph/validator.hpp"
#include "nodes/image/image_ops.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace {

using namespace lintel;
namespace fs = std::filesystem;

constexpr int kCopies = 24;
const cv::Size kPhotoSize(1920, 1440);
int default_cv_threads = 0;

const fs::path& work_dir() {
  static const fs::path dir = fs::temp_directory_path() / "lintel-bench-image-doors";
  return dir;
}

std::string photo_origin;

const cv::Mat& photo() {
  static const cv::Mat image = [] {
    const fs::path real =
        fs::path(LINTEL_SOURCE_DIR) / "../shared/data/doordetect-dev/images/DOR_S3_19.JPG";
    cv::Mat bgr = cv::imread(real.string(), cv::IMREAD_COLOR);
    photo_origin = "DoorDetect DOR_S3_19.JPG";
    if (bgr.empty()) {
      sim::SimOptions options;
      options.frames = 1;
      sim::simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/stereo_close_range.yaml",
                    (work_dir() / "sim").string(), options);
      bgr = cv::imread((work_dir() / "sim" / "left" / "000000.png").string(), cv::IMREAD_COLOR);
      photo_origin = "simulated stereo_close_range left image";
      if (bgr.empty()) std::abort();
    }
    cv::Mat out;
    cv::resize(bgr, out, kPhotoSize, 0, 0,
               bgr.size().area() > kPhotoSize.area() ? cv::INTER_AREA : cv::INTER_CUBIC);
    return out;
  }();
  return image;
}

// A folder of kCopies copies of the photo, written once.
const fs::path& photo_folder() {
  static const fs::path folder = [] {
    const fs::path dir = work_dir() / "photos";
    fs::create_directories(dir);
    for (int i = 0; i < kCopies; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "photo_%02d.jpg", i);
      if (!cv::imwrite((dir / name).string(), photo(), {cv::IMWRITE_JPEG_QUALITY, 95}))
        std::abort();
    }
    return dir;
  }();
  return folder;
}

graph::Plan image_doors_plan(int long_side_px) {
  graph::LoadOptions options;
  options.vars["working_long_side_px"] = std::to_string(long_side_px);
  options.outputs_sink_type = "io.jsonl_sink";
  const graph::Loc loc{"bench", 0, 0};
  options.outputs_params.push_back(
      {"path", YAML::Node((work_dir() / "results.jsonl").string()), loc, loc});
  options.overrides.push_back({"", "path", YAML::Node(photo_folder().string()), loc});
  graph::Diagnostics diagnostics;
  const auto doc = graph::load_pipeline(
      std::string(LINTEL_SOURCE_DIR) + "/pipelines/image_doors.yaml", options, diagnostics);
  auto plan = graph::validate(doc, all_nodes(), diagnostics);
  if (!plan || diagnostics.has_errors()) {
    std::fprintf(stderr, "%s", diagnostics.format().c_str());
    std::abort();
  }
  return *plan;
}

void BM_Pipeline(benchmark::State& state) {
  cv::setNumThreads(default_cv_threads);  // as `lintel run` leaves it
  const graph::Plan plan = image_doors_plan(static_cast<int>(state.range(0)));
  graph::RunOptions options;
  options.threads = static_cast<int>(state.range(1));
  options.progress_interval_s = 1e9;
  std::size_t frames = 0;
  for (auto _ : state) {
    graph::Executor executor(plan, options);
    const graph::RunReport report = executor.run();
    if (!report.ok()) state.SkipWithError("the pipeline failed a frame");
    frames += report.frames;
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  cv::setNumThreads(1);
}
BENCHMARK(BM_Pipeline)
    ->Args({640, 0})
    ->Args({640, 1})
    ->Args({0, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(2);

Boxes stage(const cv::Mat& bgr, int long_side_px) {
  const cv::Size size = image::working_size(bgr.size(), {.long_side_px = long_side_px});
  const cv::Mat work = image::resize_to(bgr, size);
  const cv::Mat grey = image::equalize(work, {});
  const cv::Mat smooth = image::bilateral(grey, {});
  const cv::Mat edges = image::canny(smooth, {});
  // The settings of pipelines/image_doors.yaml: LSD segments, near-identical pairs averaged.
  const image::HoughResult lines =
      image::hough_lines(edges, {.method = image::LineMethod::Lsd}, smooth);
  Boxes boxes =
      image::door_pairs(lines.vertical, lines.horizontal, work.cols, work.rows, {.fuse_iou = 0.6})
          .boxes;
  for (Box& b : boxes) b = image::map_box(b, work.size(), bgr.size());
  return boxes;
}

void report(benchmark::State& state) {
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Stage(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(stage(photo(), 640));
  report(state);
}
BENCHMARK(BM_Stage)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_StageFullSize(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(stage(photo(), 0));
  report(state);
}
BENCHMARK(BM_StageFullSize)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OpenCvBaseline(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(bench::opencv_baseline(photo()));
  report(state);
}
BENCHMARK(BM_OpenCvBaseline)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Decode(benchmark::State& state) {
  const fs::path file = photo_folder() / "photo_00.jpg";
  for (auto _ : state) benchmark::DoNotOptimize(cv::imread(file.string(), cv::IMREAD_COLOR));
  report(state);
}
BENCHMARK(BM_Decode)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  default_cv_threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat& bgr = photo();
  photo_folder();
  std::fprintf(stderr,
               "photo %d x %d (%s); lintel stage: %zu door boxes at 640, %zu at full size; "
               "OpenCV baseline: %zu pairs\n",
               bgr.cols, bgr.rows, photo_origin.c_str(), stage(bgr, 640).size(),
               stage(bgr, 0).size(), bench::opencv_baseline(bgr).size());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
