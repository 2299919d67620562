// The per-frame RGB-D door measurement (Kalman thesis 2.4) against the straightforward PCL
// chain, single-threaded, same depth image: a closed door (0.89 x 2.03 m leaf, inset 2 cm,
// casing 7 cm x 1.5 cm) 2.5 m in front of a 640x480 camera (fx 460), ray-cast with axial noise
// sigma = 1.2 mm + 1.9 mm (z - 0.4)^2 (tests/fusion/rgbd_fixtures.cpp), and a detector box 8%
// larger than the leaf on each side (190 x 430 px).
//   BM_MeasureDoor/<0|1>   fusion::measure_door, refine_edges off (1: on, the default)
//   BM_PclChain            full-frame depth -> organised pcl cloud -> crop by the box's pixels
//                          -> VoxelGrid -> SACSegmentation (RANSAC plane) -> ExtractIndices ->
//                          StatisticalOutlierRemoval -> MomentOfInertiaEstimation (OBB)
// Counters: width_err_mm / height_err_mm against the leaf's true size.
//   ./build/bench_fusion --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <pcl/features/moment_of_inertia_estimation.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "nodes/fusion/door_measurement.hpp"
#include "tests/fusion/rgbd_fixtures.hpp"

namespace {

using namespace lintel;

struct Fixture {
  testing::RenderedDoor scene;
  Box box;
};

const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture out;
    out.scene = testing::render_door(testing::DoorScene{});
    out.box = testing::grow_box(out.scene.door_box, 0.08, out.scene.camera.width,
                                out.scene.camera.height);
    return out;
  }();
  return f;
}

void set_errors(benchmark::State& state, double width, double height) {
  const auto& s = fixture().scene;
  state.counters["width_err_mm"] = (width - s.width) * 1000.0;
  state.counters["height_err_mm"] = (height - s.height) * 1000.0;
  state.counters["box_px"] =
      (fixture().box.x1 - fixture().box.x0) * 1000 + (fixture().box.y1 - fixture().box.y0);
}

void BM_MeasureDoor(benchmark::State& state) {
  const Fixture& f = fixture();
  fusion::MeasurementParams params;
  params.refine_edges = state.range(0) != 0;
  state.SetLabel(params.refine_edges ? "edges" : "plain extent");
  std::optional<fusion::DoorMeasurement> m;
  for (auto _ : state) {
    m = fusion::measure_door(f.scene.depth, f.scene.camera, f.box, &f.scene.handle_box, params);
    benchmark::DoNotOptimize(m);
  }
  if (!m) {
    state.SkipWithError("no measurement");
    return;
  }
  set_errors(state, m->width, m->height);
}
BENCHMARK(BM_MeasureDoor)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

void BM_PclChain(benchmark::State& state) {
  const Fixture& f = fixture();
  const Camera& cam = f.scene.camera;
  const cv::Mat& depth = f.scene.depth.metres;
  double width = 0, height = 0;
  for (auto _ : state) {
    auto full = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>(cam.width, cam.height);
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const float z = depth.at<float>(v, u);
        pcl::PointXYZ& p = full->at(u, v);
        if (!(z > 0.2f && z < 6.0f)) {
          p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        p.x = static_cast<float>((u - cam.cx) * z / cam.fx);
        p.y = static_cast<float>((v - cam.cy) * z / cam.fy);
        p.z = z;
      }
    full->is_dense = false;
    auto box_indices = std::make_shared<pcl::Indices>();
    for (int v = static_cast<int>(f.box.y0); v < static_cast<int>(f.box.y1); ++v)
      for (int u = static_cast<int>(f.box.x0); u < static_cast<int>(f.box.x1); ++u)
        if (std::isfinite(full->at(u, v).z)) box_indices->push_back(v * cam.width + u);
    auto crop = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(full);
    extract.setIndices(box_indices);
    extract.filter(*crop);

    auto voxels = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(crop);
    grid.setLeafSize(0.02f, 0.02f, 0.02f);
    grid.filter(*voxels);

    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(0.015);
    sac.setMaxIterations(200);
    sac.setOptimizeCoefficients(true);
    sac.setInputCloud(voxels);
    auto inliers = std::make_shared<pcl::PointIndices>();
    pcl::ModelCoefficients coefficients;
    sac.segment(*inliers, coefficients);

    auto plane = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::ExtractIndices<pcl::PointXYZ> take;
    take.setInputCloud(voxels);
    take.setIndices(inliers);
    take.filter(*plane);

    auto kept = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(plane);
    sor.setMeanK(20);
    sor.setStddevMulThresh(1.0);
    sor.filter(*kept);

    pcl::MomentOfInertiaEstimation<pcl::PointXYZ> moments;
    moments.setInputCloud(kept);
    moments.compute();
    pcl::PointXYZ min_obb, max_obb, position;
    Eigen::Matrix3f rotation;
    moments.getOBB(min_obb, max_obb, position, rotation);
    float e[3] = {max_obb.x - min_obb.x, max_obb.y - min_obb.y, max_obb.z - min_obb.z};
    std::sort(e, e + 3);
    height = e[2];  // the largest extent of an upright door
    width = e[1];
    benchmark::DoNotOptimize(position);
  }
  set_errors(state, width, height);
}
BENCHMARK(BM_PclChain)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
