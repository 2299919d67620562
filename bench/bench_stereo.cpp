// The stereo door pipeline of the DRC poster (sections A-C) on one 640x480 pair (frame 8 of
// sim/scenarios/stereo_close_range.yaml, the door 1.55 m ahead), per pair:
//   BM_StereoNodes/T     the atlas_stereo nodes through graph::NodeHarness, in order:
//                        image.equalize -> image.bilateral -> image.canny -> image.hough_lines,
//                        stereo.disparity (SGBM 3-way, half resolution, 96 disparities, padded)
//                        -> stereo.door_lines; T = OpenCV threads (1, or 2 = both cores)
//   BM_OpenCvBaseline/T  the straightforward OpenCV version of the same steps: equalizeHist,
//                        bilateralFilter, Canny 50/150, HoughLinesP + angle filter, StereoSGBM
//                        at full resolution (MODE_SGBM, 192 disparities for the same 0.25 m
//                        near limit), reprojectImageTo3D, then for each vertical segment a naive
//                        per-pixel loop over the whole image collecting the points within 4 px
//                        of it, cv::fitLine, and all pairs gated by width
// Both must find the door (counter `doors`); the program stops if either does not.
//   ./build/bench_stereo --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md, docs/stereo.md.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/register_all.hpp"
#include "sim/simulate.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace {

using namespace lintel;

struct Pair {
  Image left, right;
  StereoCamera rig;
};

const Pair& input() {
  static const Pair pair = [] {
    const auto dir = std::filesystem::temp_directory_path() / "lintel-bench-stereo";
    sim::SimOptions options;
    options.frames = 30;
    sim::simulate(std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/stereo_close_range.yaml",
                  dir.string(), options);
    Pair p;
    p.left.mat = cv::imread((dir / "left" / "000008.png").string(), cv::IMREAD_COLOR);
    p.right.mat = cv::imread((dir / "right" / "000008.png").string(), cv::IMREAD_COLOR);
    if (p.left.mat.empty() || p.right.mat.empty()) std::abort();
    Camera& c = p.rig.left;
    c.fx = c.fy = 400;
    c.cx = 319.5;
    c.cy = 239.5;
    c.width = 640;
    c.height = 480;
    c.known = true;
    c.T_base_camera = pose_from_xyz_rpy_deg({0, 0.06, 1.0, -90, 0, -90});
    p.rig.baseline = 0.12;
    return p;
  }();
  return pair;
}

template <class T>
std::shared_ptr<const T> share(T value) {
  return std::make_shared<const T>(std::move(value));
}

struct Chain {
  graph::NodeHarness equalize{all_nodes(), "image.equalize", "{method: global}"};
  graph::NodeHarness smooth{all_nodes(), "image.bilateral"};
  graph::NodeHarness edges{all_nodes(), "image.canny"};
  graph::NodeHarness lines{all_nodes(), "image.hough_lines"};
  graph::NodeHarness disparity{all_nodes(), "stereo.disparity",
                               "{num_disparities: 96, downscale: 2}"};
  graph::NodeHarness door_lines{all_nodes(), "stereo.door_lines"};

  std::size_t run(const Pair& p) {
    const auto left = share(p.left);
    equalize.feed("image", left).run();
    smooth.feed_packet("image", equalize.output_packet("image")).run();
    edges.feed_packet("image", smooth.output_packet("image")).run();
    lines.feed_packet("edges", edges.output_packet("edges")).run();
    disparity.feed("left", left).feed("right", share(p.right)).feed("stereo", share(p.rig)).run();
    door_lines.feed_packet("vertical", lines.output_packet("vertical"))
        .feed_packet("horizontal", lines.output_packet("horizontal"))
        .feed("image", left)
        .feed_packet("disparity", disparity.output_packet("disparity"))
        .feed("stereo", share(p.rig))
        .run();
    return door_lines.output<Doors>("doors")->size();
  }
};

void BM_StereoNodes(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  Chain chain;
  std::size_t doors = chain.run(input());
  if (doors == 0) {
    std::fprintf(stderr, "bench_stereo: the nodes found no door\n");
    std::abort();
  }
  for (auto _ : state) benchmark::DoNotOptimize(doors = chain.run(input()));
  state.counters["doors"] = static_cast<double>(doors);
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The same steps written the obvious way with OpenCV.
std::size_t baseline(const Pair& p) {
  cv::Mat grey, equalized, smooth, edges;
  cv::cvtColor(p.left.mat, grey, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(grey, equalized);
  cv::bilateralFilter(equalized, smooth, 5, 40, 3);
  cv::Canny(smooth, edges, 50, 150);
  std::vector<cv::Vec4i> segments;
  cv::HoughLinesP(edges, segments, 1, CV_PI / 180, 30, 96, 5);
  std::vector<cv::Vec4i> vertical;
  for (const auto& s : segments) {
    const double angle = std::atan2(std::abs(s[3] - s[1]), std::abs(s[2] - s[0])) * 180 / CV_PI;
    if (angle >= 80) vertical.push_back(s);
  }
  cv::Mat right_grey, disparity16, disparity, points;
  cv::cvtColor(p.right.mat, right_grey, cv::COLOR_BGR2GRAY);
  auto sgbm = cv::StereoSGBM::create(0, 192, 5, 8 * 25, 32 * 25, 1, 31, 10, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM);
  sgbm->compute(grey, right_grey, disparity16);
  disparity16.convertTo(disparity, CV_32F, 1.0 / 16);
  const Camera& c = p.rig.left;
  cv::Matx44d Q(1, 0, 0, -c.cx, 0, 1, 0, -c.cy, 0, 0, 0, c.fx, 0, 0, 1.0 / p.rig.baseline, 0);
  cv::reprojectImageTo3D(disparity, points, Q, true);
  // Per segment: every pixel of the image tested against the segment (naive loop).
  struct Line3 {
    cv::Vec6f line;
  };
  std::vector<Line3> lines;
  for (const auto& s : vertical) {
    const cv::Point2d a(s[0], s[1]), b(s[2], s[3]);
    const cv::Point2d d = b - a;
    const double length = std::hypot(d.x, d.y);
    std::vector<cv::Point3f> support;
    for (int v = 0; v < points.rows; ++v)
      for (int u = 0; u < points.cols; ++u) {
        const cv::Point2d q(u - a.x, v - a.y);
        const double t = (q.x * d.x + q.y * d.y) / (length * length);
        if (t < 0 || t > 1) continue;
        if (std::abs(q.x * d.y - q.y * d.x) / length > 4) continue;
        const cv::Vec3f pt = points.at<cv::Vec3f>(v, u);
        if (disparity.at<float>(v, u) <= 0 || pt[2] > 100) continue;
        support.emplace_back(pt[0], pt[1], pt[2]);
      }
    if (support.size() < 20) continue;
    Line3 line;
    cv::fitLine(support, line.line, cv::DIST_L2, 0, 0.01, 0.01);
    lines.push_back(line);
  }
  std::size_t doors = 0;
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      // Optical frame: horizontal distance = in x-z at the same y.
      const auto& l1 = lines[i].line;
      const auto& l2 = lines[j].line;
      const double width = std::hypot(l1[3] - l2[3], l1[5] - l2[5]);
      doors += width >= 0.75 && width <= 1.05 ? 1 : 0;
    }
  return doors;
}

void BM_OpenCvBaseline(benchmark::State& state) {
  cv::setNumThreads(static_cast<int>(state.range(0)));
  std::size_t doors = baseline(input());
  if (doors == 0) {
    std::fprintf(stderr, "bench_stereo: the baseline found no door pair\n");
    std::abort();
  }
  for (auto _ : state) benchmark::DoNotOptimize(doors = baseline(input()));
  state.counters["doors"] = static_cast<double>(doors);
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_StereoNodes)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OpenCvBaseline)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
