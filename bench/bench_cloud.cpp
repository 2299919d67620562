// Generic cloud nodes against the straightforward PCL code, single-threaded, same clouds:
//   BM_FitPlane/<estimator>   cloud.fit_plane (through graph::NodeHarness) on a 2 m x 2 m
//                             wall 2 m away, 14,000 points with Kinect axial noise at 2 m
//                             (sigma = 1.2 mm + 1.9 mm (z - 0.4)^2 = 6.1 mm, Nguyen et al.
//                             2012) and 6,000 uniform outliers (30 %), threshold 3 sigma
//   BM_PclSacSegmentation     pcl::SACSegmentation (RANSAC plane, same threshold) on the same
//   BM_Normals/<method>       cloud.normals on an organised 320 x 240 depth image of the wall
//   BM_PclNormalEstimation    pcl::NormalEstimation, radius 5 cm, on the same points
//   BM_Clusters / BM_PclEuclideanClusterExtraction   the wall split into 4 separated tiles
// Counters: angle_deg / offset_mm = error of the fitted plane against the true one;
// inliers = points in the model; ratio lines are in docs/benchmarks.md.
//   ./build/bench_cloud --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <cmath>
#include <random>

#include "graph/testing.hpp"
#include "nodes/common/cloud_models.hpp"
#include "nodes/common/types.hpp"
#include "nodes/register_all.hpp"

namespace {

using namespace lintel;

constexpr double kWallX = 2.0;
double kinect_sigma(double z) {
  return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
}

// Wall x = 2 (normal -x towards the sensor at the origin), y, z in [-1, 1].
std::shared_ptr<const CloudXYZ> wall_with_outliers() {
  static const auto cloud = [] {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> side(-1, 1);
    std::normal_distribution<double> noise(0, kinect_sigma(kWallX));
    auto out = std::make_shared<CloudXYZ>();
    for (int i = 0; i < 14000; ++i)
      out->push_back(pcl::PointXYZ(static_cast<float>(kWallX + noise(rng)),
                                   static_cast<float>(side(rng)), static_cast<float>(side(rng))));
    std::uniform_real_distribution<double> depth(0.5, 3.5);
    for (int i = 0; i < 6000; ++i)
      out->push_back(pcl::PointXYZ(static_cast<float>(depth(rng)), static_cast<float>(side(rng)),
                                   static_cast<float>(side(rng))));
    return std::shared_ptr<const CloudXYZ>(out);
  }();
  return cloud;
}

void report_plane(benchmark::State& state, const Eigen::Vector4d& c, std::size_t inliers) {
  const Eigen::Vector3d n = c.head<3>().normalized();
  state.counters["angle_deg"] = std::acos(std::min(1.0, std::abs(n.x()))) * 180.0 / M_PI;
  state.counters["offset_mm"] = std::abs(std::abs(c[3] / c.head<3>().norm()) - kWallX) * 1000.0;
  state.counters["inliers"] = static_cast<double>(inliers);
}

const char* const kEstimators[] = {"ransac", "msac", "rmsac", "mlesac", "lmeds", "prosac"};
const double kThreshold = 3 * kinect_sigma(kWallX);

void BM_FitPlane(benchmark::State& state) {
  const std::string estimator = kEstimators[state.range(0)];
  state.SetLabel(estimator);
  graph::NodeHarness fit(all_nodes(), "cloud.fit_plane",
                         "{estimator: " + estimator + ", distance_threshold_m: " +
                             std::to_string(kThreshold) + ", max_iterations: 1000}");
  fit.feed("cloud", wall_with_outliers());
  for (auto _ : state) fit.run();
  const auto planes = fit.output<Planes>("planes");
  if (planes->empty()) {
    state.SkipWithError("no plane");
    return;
  }
  report_plane(state, (*planes)[0].coefficients, (*planes)[0].inliers.size());
}
BENCHMARK(BM_FitPlane)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

void BM_PclSacSegmentation(benchmark::State& state) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(kThreshold);
  seg.setMaxIterations(1000);
  seg.setOptimizeCoefficients(true);
  seg.setInputCloud(wall_with_outliers());
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  for (auto _ : state) seg.segment(inliers, coefficients);
  const auto& v = coefficients.values;
  report_plane(state, Eigen::Vector4d(v[0], v[1], v[2], v[3]), inliers.indices.size());
}
BENCHMARK(BM_PclSacSegmentation)->Unit(benchmark::kMillisecond);

// The wall seen by a 320 x 240 depth camera at the origin looking along +x (in the base frame).
std::shared_ptr<const CloudXYZ> organised_wall() {
  static const auto cloud = [] {
    std::mt19937 rng(1);
    std::normal_distribution<double> noise(0, kinect_sigma(kWallX));
    auto out = std::make_shared<CloudXYZ>(320, 240);
    const double f = 285.0;  // Kinect-like focal length at 320 x 240, px
    for (std::uint32_t r = 0; r < 240; ++r)
      for (std::uint32_t c = 0; c < 320; ++c) {
        const double depth = kWallX + noise(rng);
        out->at(c, r) =
            pcl::PointXYZ(static_cast<float>(depth), static_cast<float>(-(c - 160.0) / f * depth),
                          static_cast<float>(-(r - 120.0) / f * depth));
      }
    return std::shared_ptr<const CloudXYZ>(out);
  }();
  return cloud;
}

const Pose& camera_pose() {  // optical frame -> base frame: z -> x, x -> -y, y -> -z
  static const Pose pose{pose_from_xyz_rpy_deg({0, 0, 0, -90, 0, -90})};
  return pose;
}

const char* const kNormalMethods[] = {"{method: radius, radius_m: 0.05}", "{method: knn, k: 20}",
                                      "{method: integral_image, smoothing_size_px: 10}"};

void BM_Normals(benchmark::State& state) {
  state.SetLabel(kNormalMethods[state.range(0)]);
  graph::NodeHarness normals(all_nodes(), "cloud.normals", kNormalMethods[state.range(0)]);
  normals.feed("cloud", organised_wall())
      .feed("sensor_pose", std::make_shared<const Pose>(camera_pose()));
  for (auto _ : state) normals.run();
  // Mean angle between estimated normals and the true -x.
  double sum = 0;
  int count = 0;
  for (const auto& p : *normals.output<CloudXYZINormal>("cloud")) {
    if (!std::isfinite(p.normal_x)) continue;
    sum += std::acos(std::min(1.0f, std::abs(p.normal_x))) * 180.0 / M_PI;
    ++count;
  }
  state.counters["mean_err_deg"] = count ? sum / count : -1;
  state.counters["with_normal"] = count;
}
BENCHMARK(BM_Normals)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_PclNormalEstimation(benchmark::State& state) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> estimator;
  estimator.setInputCloud(organised_wall());
  estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  estimator.setRadiusSearch(0.05);
  pcl::PointCloud<pcl::Normal> normals;
  for (auto _ : state) estimator.compute(normals);
}
BENCHMARK(BM_PclNormalEstimation)->Unit(benchmark::kMillisecond);

// The wall points (no outliers) cut into four tiles with 10 cm gaps.
std::shared_ptr<const CloudXYZ> tiles() {
  static const auto cloud = [] {
    auto out = std::make_shared<CloudXYZ>();
    for (const auto& p : *wall_with_outliers()) {
      if (std::abs(p.x - kWallX) > 0.05f || std::abs(p.y) < 0.05f || std::abs(p.z) < 0.05f)
        continue;
      out->push_back(p);
    }
    return std::shared_ptr<const CloudXYZ>(out);
  }();
  return cloud;
}

void BM_Clusters(benchmark::State& state) {
  graph::NodeHarness clusters(all_nodes(), "cloud.euclidean_clusters",
                              "{tolerance_m: 0.04, min_points: 50}");
  clusters.feed("cloud", tiles());
  for (auto _ : state) clusters.run();
  state.counters["clusters"] =
      static_cast<double>(clusters.output<Clusters>("clusters")->indices.size());
}
BENCHMARK(BM_Clusters)->Unit(benchmark::kMillisecond);

void BM_PclEuclideanClusterExtraction(benchmark::State& state) {
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
  extraction.setInputCloud(tiles());
  extraction.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  extraction.setClusterTolerance(0.04);
  extraction.setMinClusterSize(50);
  std::vector<pcl::PointIndices> clusters;
  for (auto _ : state) {
    clusters.clear();
    extraction.extract(clusters);
  }
  state.counters["clusters"] = static_cast<double>(clusters.size());
}
BENCHMARK(BM_PclEuclideanClusterExtraction)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
