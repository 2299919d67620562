// AprilTag detection speed, one thread, on the first frame of
// sim/scenarios/door_tags_ground_truth.yaml (12 tag36h11 tags of 0.12 m on a door and its wall,
// ~2 m away) rendered at 640x480 (fx 350) and 1280x720 (fx 700):
//   BM_Detect/W/D        groundtruth::TagDetector (libapriltag 3.3), decimation D, refine_edges on
//   BM_ArucoBaseline/W   OpenCV's aruco module, DICT_APRILTAG_36h11, default parameters
//   ./build/bench_tags --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Counters: fps, tags found. Figures and the command: docs/benchmarks.md, "AprilTag detection".
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>
#ifdef LINTEL_HAVE_ARUCO
#include <opencv2/aruco.hpp>
#endif

#include "groundtruth/tag_detector.hpp"
#include "sim/simulate.hpp"

namespace {

namespace fs = std::filesystem;
using namespace lintel;

// Frame 0 of the door scenario rendered at `width` (640x480 or 1280x720), grey.
const cv::Mat& image(int width) {
  static std::map<int, cv::Mat> cache;
  if (auto it = cache.find(width); it != cache.end()) return it->second;
  const fs::path dir = fs::temp_directory_path() / ("lintel-bench-tags-" + std::to_string(width));
  std::ifstream in(fs::path(LINTEL_SOURCE_DIR) / "sim/scenarios/door_tags_ground_truth.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  if (width == 640)
    yaml = std::regex_replace(
        yaml, std::regex(R"(intrinsics: \{[^}]*\})"),
        "intrinsics: {width: 640, height: 480, fx: 350, fy: 350, cx: 319.5, cy: 239.5}");
  fs::create_directories(dir);
  const fs::path scenario = dir / "scenario.yaml";
  std::ofstream(scenario) << yaml;
  sim::SimOptions options;
  options.frames = 1;
  sim::simulate(scenario.string(), (dir / "data").string(), options);
  cache[width] = cv::imread((dir / "data/color/000000.png").string(), cv::IMREAD_GRAYSCALE);
  return cache[width];
}

void BM_Detect(benchmark::State& state) {
  const cv::Mat& gray = image(static_cast<int>(state.range(0)));
  groundtruth::TagDetectorParams params;
  params.decimation = static_cast<double>(state.range(1));
  params.threads = 1;
  const groundtruth::TagDetector detector(params);
  std::size_t found = 0;
  for (auto _ : state) {
    const auto tags =
        detector.detect({gray.data, gray.cols, gray.rows, static_cast<int>(gray.step)});
    found = tags.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["tags"] = static_cast<double>(found);
}
BENCHMARK(BM_Detect)
    ->Args({640, 1})
    ->Args({640, 2})
    ->Args({1280, 1})
    ->Args({1280, 2})
    ->Args({1280, 4})
    ->Unit(benchmark::kMillisecond);

#ifdef LINTEL_HAVE_ARUCO
void BM_ArucoBaseline(benchmark::State& state) {
  cv::setNumThreads(1);
  const cv::Mat& gray = image(static_cast<int>(state.range(0)));
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  std::size_t found = 0;
  for (auto _ : state) {
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> ids;
    cv::aruco::detectMarkers(gray, dictionary, corners, ids, params);
    found = ids.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["tags"] = static_cast<double>(found);
}
BENCHMARK(BM_ArucoBaseline)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
