// Decoding and NMS of a YOLOv8 output [1, 4 + C, 8400] (640 x 640 input, C = 80 COCO-sized and
// C = 2 door/handle), single-threaded:
//   BM_LintelDecodeNms/C   detect::decode_yolo + detect::non_max_suppression (detect.onnx)
//   BM_OpenCvBaseline/C    the straightforward OpenCV loop: cv::transpose to [8400, 4 + C],
//                          cv::minMaxLoc over each row's class scores, cv::Rect2d boxes,
//                          cv::dnn::NMSBoxes with boxes shifted by class (class-wise NMS;
//                          OpenCV 4.6 has no NMSBoxesBatched)
// The synthetic output has 40 objects, each seen by ~15 neighbouring anchors with jittered boxes
// and scores (what a trained head produces), and low scores elsewhere; both paths keep the same
// 40 boxes (checked once before timing).
//   ./build/bench_detect --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <random>
#include <stdexcept>

#include "nodes/detect/yolo_decode.hpp"

namespace {

using namespace lintel;

constexpr int kAnchors = 8400;
constexpr int kObjects = 40;
constexpr float kThreshold = 0.25f;
constexpr float kNmsIou = 0.45f;

cv::Mat synthetic_output(int classes) {
  const int sizes[3] = {1, 4 + classes, kAnchors};
  cv::Mat out(3, sizes, CV_32F, cv::Scalar(0));
  float* data = out.ptr<float>();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> low(0.0f, 0.05f), jitter(-3.0f, 3.0f), pos(40, 600);
  for (int a = 0; a < kAnchors; ++a) {
    data[0 * kAnchors + a] = pos(rng);
    data[1 * kAnchors + a] = pos(rng);
    data[2 * kAnchors + a] = 20;
    data[3 * kAnchors + a] = 20;
    for (int c = 0; c < classes; ++c) data[(4 + c) * kAnchors + a] = low(rng);
  }
  for (int o = 0; o < kObjects; ++o) {
    // Objects on a grid, far enough apart never to suppress each other.
    const float cx = 40 + 90.0f * static_cast<float>(o % 7),
                cy = 40 + 90.0f * static_cast<float>(o / 7);
    const int cls = o % classes;
    for (int k = 0; k < 15; ++k) {
      const int a = (o * 197 + k * 13) % kAnchors;
      data[0 * kAnchors + a] = cx + jitter(rng);
      data[1 * kAnchors + a] = cy + jitter(rng);
      data[2 * kAnchors + a] = 50 + jitter(rng);
      data[3 * kAnchors + a] = 70 + jitter(rng);
      data[(4 + cls) * kAnchors + a] = 0.5f + 0.03f * static_cast<float>(k);
    }
  }
  return out;
}

std::size_t lintel_decode(const cv::Mat& out) {
  detect::DecodeOptions options;
  options.layout = detect::YoloLayout::V8;
  options.score_threshold = kThreshold;
  return detect::non_max_suppression(detect::decode_yolo(out, options), kNmsIou, 300, false).size();
}

std::size_t opencv_decode(const cv::Mat& out) {
  const int rows = out.size[1];
  const cv::Mat view(rows, kAnchors, CV_32F, const_cast<float*>(out.ptr<float>()));
  cv::Mat anchors;
  cv::transpose(view, anchors);  // [8400, 4 + C]
  std::vector<cv::Rect2d> boxes;
  std::vector<float> scores;
  for (int a = 0; a < anchors.rows; ++a) {
    const cv::Mat row = anchors.row(a);
    double best = 0;
    cv::Point where;
    cv::minMaxLoc(row.colRange(4, rows), nullptr, &best, nullptr, &where);
    if (best < kThreshold) continue;
    const float* v = row.ptr<float>();
    // Class-wise NMS in one call (OpenCV 4.6 has no NMSBoxesBatched): shift each class's boxes
    // far apart so that boxes of different classes never overlap.
    boxes.emplace_back(v[0] - v[2] / 2 + 8192.0 * where.x, v[1] - v[3] / 2, v[2], v[3]);
    scores.push_back(static_cast<float>(best));
  }
  std::vector<int> kept;
  cv::dnn::NMSBoxes(boxes, scores, kThreshold, kNmsIou, kept);
  return kept.size();
}

void check(int classes) {
  const cv::Mat out = synthetic_output(classes);
  const std::size_t a = lintel_decode(out), b = opencv_decode(out);
  if (a != static_cast<std::size_t>(kObjects) || b != a)
    throw std::runtime_error("decoders disagree: lintel " + std::to_string(a) + ", OpenCV " +
                             std::to_string(b) + ", expected " + std::to_string(kObjects));
}

void BM_LintelDecodeNms(benchmark::State& state) {
  cv::setNumThreads(1);
  const int classes = static_cast<int>(state.range(0));
  check(classes);
  const cv::Mat out = synthetic_output(classes);
  for (auto _ : state) benchmark::DoNotOptimize(lintel_decode(out));
}

void BM_OpenCvBaseline(benchmark::State& state) {
  cv::setNumThreads(1);
  const int classes = static_cast<int>(state.range(0));
  const cv::Mat out = synthetic_output(classes);
  for (auto _ : state) benchmark::DoNotOptimize(opencv_decode(out));
}

BENCHMARK(BM_LintelDecodeNms)->Arg(2)->Arg(80)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenCvBaseline)->Arg(2)->Arg(80)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
