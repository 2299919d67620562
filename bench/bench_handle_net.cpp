// The handle heat-map network (models/handle_net.onnx) on one simulated 448 x 448 RGB-D frame
// (frame 0 of tests/detect/handle_scenes/lever_test00000.yaml, a lever 0.96 m away, Kinect-class
// depth), single-threaded (cv::setNumThreads(1)), with the allocator set as `lintel` sets it
// (apps/lintel/main.cpp: freed memory kept for reuse):
//   BM_LintelHandleNode    detect.handle_heatmap through graph::NodeHarness, as
//                          pipelines/handle_cnn_rgbd.yaml configures it: blob, depth plane,
//                          forward, peak, front depth, 3D point, quaternion
//   BM_OpenCvBaseline      the straightforward OpenCV DNN loop: cv::dnn::blobFromImage, the
//                          depth plane by cv::min / cv::resize into the blob, Net::forward,
//                          cv::minMaxLoc on channel 0 and the depth at the peak
//   BM_*/0 run with glibc's default allocator settings instead (fresh pages every frame).
//   ./build/bench_handle_net --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md ("Handle heat-map network").
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/io/dataset.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

namespace {

using namespace lintel;
namespace fs = std::filesystem;

const fs::path kSource = LINTEL_SOURCE_DIR;
constexpr int kSize = 448;

struct Frame {
  cv::Mat bgr, metres;
  Camera camera;
};

const Frame& frame() {
  static const Frame f = [] {
    const fs::path out = fs::temp_directory_path() / "lintel_bench_handle_net";
    sim::SimOptions options;
    options.frames = 1;
    sim::simulate((kSource / "tests/detect/handle_scenes/lever_test00000.yaml").string(),
                  out.string(), options);
    const io::Dataset dataset = io::read_dataset(out);
    const io::SensorInfo& color = *dataset.find_sensor("color");
    Frame r;
    r.bgr = cv::imread((out / dataset.frames[0].file("color")).string(), cv::IMREAD_COLOR);
    cv::Mat raw =
        cv::imread((out / dataset.frames[0].file("depth")).string(), cv::IMREAD_UNCHANGED);
    cv::resize(raw, raw, r.bgr.size(), 0, 0, cv::INTER_NEAREST);  // registered (same camera)
    raw.convertTo(r.metres, CV_32F, *dataset.find_sensor("depth")->depth_scale);
    const io::CameraIntrinsics& k = *color.intrinsics;
    r.camera.fx = k.fx;
    r.camera.fy = k.fy;
    r.camera.cx = k.cx;
    r.camera.cy = k.cy;
    r.camera.width = k.width;
    r.camera.height = k.height;
    r.camera.known = true;
    fs::remove_all(out);
    return r;
  }();
  return f;
}

// range(0): 1 keeps freed memory for reuse as `lintel` does, 0 glibc's defaults.
void set_allocator(const benchmark::State& state) {
  mallopt(M_MMAP_THRESHOLD, state.range(0) ? 256 << 20 : 128 << 10);
  mallopt(M_TRIM_THRESHOLD, state.range(0) ? 512 << 20 : 128 << 10);
}

void BM_LintelHandleNode(benchmark::State& state) {
  set_allocator(state);
  cv::setNumThreads(1);
  const Frame& f = frame();
  graph::NodeHarness node(all_nodes(), "detect.handle_heatmap",
                          "{model: " + (kSource / "models/handle_net.onnx").string() +
                              ", input_size: [448, 448], resize: stretch, input_channels: rgbd, "
                              "depth_max_m: 8.0, min_score: 0.5}");
  node.feed("image", std::make_shared<const Image>(Image{f.bgr}))
      .feed("depth", std::make_shared<const Depth>(Depth{f.metres}))
      .feed("camera", std::make_shared<const Camera>(f.camera));
  for (auto _ : state) node.run();
  state.counters["handles"] = static_cast<double>(node.output<Handles>("handles")->size());
}

void BM_OpenCvBaseline(benchmark::State& state) {
  set_allocator(state);
  cv::setNumThreads(1);
  const Frame& f = frame();
  cv::dnn::Net net = cv::dnn::readNetFromONNX((kSource / "models/handle_net.onnx").string());
  double found = 0;
  for (auto _ : state) {
    cv::Mat rgb = cv::dnn::blobFromImage(f.bgr, 1 / 255.0, cv::Size(kSize, kSize), cv::Scalar(),
                                         true, false, CV_32F);
    const int shape[] = {1, 4, kSize, kSize};
    cv::Mat blob(4, shape, CV_32F);
    std::copy(rgb.ptr<float>(), rgb.ptr<float>() + 3 * kSize * kSize, blob.ptr<float>());
    cv::Mat plane(kSize, kSize, CV_32F, blob.ptr<float>() + 3 * kSize * kSize), depth;
    cv::resize(cv::min(f.metres, 8.0) / 8.0, plane, plane.size(), 0, 0, cv::INTER_NEAREST);
    net.setInput(blob);
    const cv::Mat out = net.forward();
    const cv::Mat heat(out.size[2], out.size[3], CV_32F, const_cast<float*>(out.ptr<float>()));
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(heat, nullptr, &best, nullptr, &at);
    const float z =
        f.metres.at<float>(at.y * f.metres.rows / heat.rows, at.x * f.metres.cols / heat.cols);
    found = best >= 0.5 && z > 0 ? 1 : 0;
    benchmark::DoNotOptimize(z);
  }
  state.counters["handles"] = found;
}

BENCHMARK(BM_LintelHandleNode)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvBaseline)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
