// Open-doorway detection on one 640x480 Kinect cloud (the first frame of
// sim/scenarios/wheelchair_table1_two_doors_open.yaml: two open doorways 2.7 m ahead, straight
// on), single-threaded:
//   BM_DoorwayDetect       doorway.detect's path: collect_points + detect_doorways
//   BM_DoorwayPclBaseline  the paper done the straightforward PCL way (pcl_baseline.hpp):
//                          VoxelGrid, NormalEstimation, SACSegmentation per wall, octree
//                          radiusSearch stepping a δ-sphere along each wall
// Both start from the same base-frame cloud and must find the same doorways; the program
// checks that before timing and stops if not.
//   ./build/bench_doorway --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Figures and the command that produced them: docs/benchmarks.md, docs/doorway.md.
#include <benchmark/benchmark.h>
#include <pcl/common/transforms.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "nodes/common/types.hpp"
#include "nodes/doorway/cloud_points.hpp"
#include "nodes/doorway/doorway_detector.hpp"
#include "nodes/doorway/pcl_baseline.hpp"
#include "sim/simulate.hpp"

#ifndef LINTEL_SOURCE_DIR
#define LINTEL_SOURCE_DIR "."
#endif

namespace {

using namespace lintel;

struct Input {
  CloudXYZ cloud;  // base frame, organised 640 x 480
  Eigen::Vector2d viewpoint;
  doorway::DoorwayParams params;
};

const Input& input() {
  static const Input in = [] {
    Input i;
    const auto dir = std::filesystem::temp_directory_path() / "lintel-bench-doorway";
    sim::SimOptions options;
    options.frames = 1;
    sim::simulate(
        std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/wheelchair_table1_two_doors_open.yaml",
        dir.string(), options);
    CloudXYZ sensor_frame;
    if (pcl::io::loadPCDFile((dir / "cloud" / "000000.pcd").string(), sensor_frame) != 0)
      std::abort();
    // The scenario's Kinect mount (sensor.yaml T_base_sensor).
    const Eigen::Isometry3d T_base_sensor = pose_from_xyz_rpy_deg({0.3, 0, 0.9, -95, 0, -90});
    pcl::transformPointCloud(sensor_frame, i.cloud, Eigen::Affine3d(T_base_sensor.matrix()));
    i.viewpoint = T_base_sensor.translation().head<2>();
    return i;
  }();
  return in;
}

Doorways fast(const Input& in) {
  const doorway::DetectionPoints points =
      doorway::collect_points(in.cloud, in.params.min_height_m, 4);
  return doorway::detect_doorways(points.points, points.fit_points, in.viewpoint, in.params);
}

Doorways baseline(const Input& in) {
  return doorway::detect_doorways_pcl_baseline(in.cloud, in.viewpoint, in.params);
}

// "Same doorway": the baseline fits its walls on 3 cm voxels with PCL's RANSAC and marches in
// 1 cm steps, so its planes and gap ends differ from the fast path's by a few centimetres;
// lintel eval matches at 30 cm.
constexpr double kSameCentre = 0.05, kSameWidth = 0.06;

void check_same_doorways() {
  const Input& in = input();
  const Doorways a = fast(in), b = baseline(in);
  std::fprintf(stderr, "cloud %u x %u; fast path: %zu doorways, PCL baseline: %zu\n",
               in.cloud.width, in.cloud.height, a.size(), b.size());
  bool same = a.size() == b.size() && !a.empty();
  for (const Doorway& d : a) {
    bool matched = false;
    for (const Doorway& e : b)
      matched = matched || ((d.center - e.center).norm() < kSameCentre &&
                            std::abs(d.width - e.width) < kSameWidth);
    same = same && matched;
    std::fprintf(stderr, "  doorway at (%.3f, %.3f) width %.3f m\n", d.center.x(), d.center.y(),
                 d.width);
  }
  for (const Doorway& e : b)
    std::fprintf(stderr, "  baseline at (%.3f, %.3f) width %.3f m\n", e.center.x(), e.center.y(),
                 e.width);
  if (!same) {
    std::fprintf(stderr, "the two implementations disagree; not timing them\n");
    std::exit(1);
  }
}

void BM_DoorwayDetect(benchmark::State& state) {
  const Input& in = input();
  for (auto _ : state) benchmark::DoNotOptimize(fast(in));
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DoorwayDetect)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DoorwayPclBaseline(benchmark::State& state) {
  const Input& in = input();
  for (auto _ : state) benchmark::DoNotOptimize(baseline(in));
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DoorwayPclBaseline)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  check_same_doorways();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
