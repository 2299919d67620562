// cloud.fit_plane and cloud.fit_line on hand-made clouds with known models: every estimator
// recovers a noisy plane among outliers, the axis constraints pick the wall or the floor,
// several planes come out one after another, per-cluster fitting, and NaN / empty / too
// small inputs give no model.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "graph/diagnostics.hpp"
#include "graph/testing.hpp"
#include "node_test_utils.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;

const float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

template <class PointT>
std::shared_ptr<const pcl::PointCloud<PointT>> share(pcl::PointCloud<PointT> cloud) {
  return std::make_shared<const pcl::PointCloud<PointT>>(std::move(cloud));
}

// `count` points on the plane n.p + d = 0 (n unit) over a 2 m x 2 m patch around the foot
// of the origin, with Gaussian noise sigma_m along n.
void add_plane(CloudXYZ& cloud, const Eigen::Vector3d& n, double d, int count, double sigma_m,
               std::mt19937& rng) {
  const Eigen::Vector3d u = n.unitOrthogonal();
  const Eigen::Vector3d v = n.cross(u);
  std::uniform_real_distribution<double> side(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, sigma_m);
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d p = -d * n + side(rng) * u + side(rng) * v + noise(rng) * n;
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  }
}

void add_outliers(CloudXYZ& cloud, int count, std::mt19937& rng) {
  std::uniform_real_distribution<float> box(-1.5f, 1.5f);
  for (int i = 0; i < count; ++i)
    cloud.push_back(pcl::PointXYZ(box(rng) + 2.0f, box(rng), box(rng) + 1.0f));
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * kRadToDeg;
}

// A tilted plane 2 m ahead: 700 points with sigma 2 mm, plus 300 uniform outliers (30 %).
const Eigen::Vector3d kNormal = Eigen::Vector3d(-1, 0.3, 0.2).normalized();  // faces the origin
constexpr double kOffset = 2.0;
constexpr double kSigma = 0.002;

CloudXYZ noisy_plane_with_outliers() {
  std::mt19937 rng(7);
  CloudXYZ cloud;
  add_plane(cloud, kNormal, kOffset, 700, kSigma, rng);
  add_outliers(cloud, 300, rng);
  return cloud;
}

class EveryEstimator : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryEstimator, RecoversANoisyPlaneAmongOutliers) {
  NodeHarness fit(
      node_registry(), "cloud.fit_plane",
      "{estimator: " + GetParam() + ", distance_threshold_m: 0.006, max_iterations: 500}");
  fit.feed("cloud", share(noisy_plane_with_outliers()));
  fit.run();
  const auto planes = fit.output<Planes>("planes");
  ASSERT_EQ(planes->size(), 1u);
  const Plane& plane = (*planes)[0];
  // The least-squares refit over ~700 inliers has a normal error of about
  // sigma / (extent * sqrt(N)) = 0.002 / (1.2 * 26) rad = 0.004 deg and an offset error of
  // sigma / sqrt(N) = 0.08 mm; outliers that fall inside the +-3 sigma band (about 1 % of
  // them) add less than that. 0.3 deg and 1 mm leave room for all estimators.
  EXPECT_LT(angle_deg(plane.coefficients.head<3>(), kNormal), 0.3)
      << plane.coefficients.transpose();
  EXPECT_GT(plane.coefficients.head<3>().dot(kNormal), 0.99);  // oriented towards the origin
  EXPECT_NEAR(plane.coefficients[3], kOffset, 0.001);
  // +-3 sigma keeps 99.7 % of the 700 plane points; up to a few outliers join.
  EXPECT_GE(plane.inliers.size(), 680u);
  EXPECT_LE(plane.inliers.size(), 720u);
  EXPECT_NEAR(plane.rms_m, kSigma, 0.0005);  // RMS of the inliers ~ sigma
  EXPECT_EQ(fit.output<CloudXYZ>("inliers")->size(), plane.inliers.size());
  EXPECT_EQ(fit.output<CloudXYZ>("outliers")->size(), 1000u - plane.inliers.size());
}

INSTANTIATE_TEST_SUITE_P(CloudFitPlane, EveryEstimator,
                         ::testing::Values("ransac", "msac", "rmsac", "mlesac", "lmeds", "prosac"));

// A floor (z = 0, 1200 points) and a wall (x = 2, 600 points), 2 mm noise.
CloudXYZ floor_and_wall() {
  std::mt19937 rng(3);
  CloudXYZ cloud;
  add_plane(cloud, Eigen::Vector3d::UnitZ(), 0.0, 1200, kSigma, rng);
  add_plane(cloud, -Eigen::Vector3d::UnitX(), 2.0, 600, kSigma, rng);
  return cloud;
}

// Every estimator under the axis constraints. MSAC, RMSAC and MLESAC once failed here: PCL's
// constrained models report a constraint-breaking first sample as a perfect fit.
TEST_P(EveryEstimator, FindsTheWallAndTheFloorUnderAxisConstraints) {
  const auto cloud = share(floor_and_wall());
  for (const char* model : {"parallel", "perpendicular"}) {
    // LMedS minimises the median residual over all points, so its model must hold more than
    // half of them (50 % breakdown point); the wall holds a third: only the floor applies.
    if (GetParam() == "lmeds" && std::string(model) == "parallel") continue;
    NodeHarness fit(node_registry(), "cloud.fit_plane",
                    "{model: " + std::string(model) + ", estimator: " + GetParam() +
                        ", distance_threshold_m: 0.006, max_iterations: 500}");
    fit.feed("cloud", cloud);
    fit.run();
    const auto planes = fit.output<Planes>("planes");
    ASSERT_EQ(planes->size(), 1u) << model;
    const Eigen::Vector3d expected =
        std::string(model) == "parallel" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    EXPECT_LT(angle_deg((*planes)[0].coefficients.head<3>(), expected), 0.5) << model;
    EXPECT_GE((*planes)[0].inliers.size(), std::string(model) == "parallel" ? 590u : 1180u)
        << model;
  }
}

TEST(CloudFitPlane, ConstraintsChooseWallOrFloor) {
  const auto cloud = share(floor_and_wall());
  NodeHarness free_fit(node_registry(), "cloud.fit_plane", "{distance_threshold_m: 0.006}");
  free_fit.feed("cloud", cloud);
  free_fit.run();
  ASSERT_EQ(free_fit.output<Planes>("planes")->size(), 1u);
  EXPECT_LT(angle_deg((*free_fit.output<Planes>("planes"))[0].coefficients.head<3>(),
                      Eigen::Vector3d::UnitZ()),
            0.5)
      << "the larger plane (floor) wins without a constraint";

  NodeHarness wall(node_registry(), "cloud.fit_plane",
                   "{model: parallel, axis: [0, 0, 1], distance_threshold_m: 0.006}");
  wall.feed("cloud", cloud);
  wall.run();
  const auto walls = wall.output<Planes>("planes");
  ASSERT_EQ(walls->size(), 1u);
  EXPECT_LT(angle_deg((*walls)[0].coefficients.head<3>(), Eigen::Vector3d::UnitX()), 0.5);
  EXPECT_NEAR((*walls)[0].coefficients[3], 2.0, 0.001);
  EXPECT_LT((*walls)[0].coefficients[0], 0);  // normal towards the origin: -x

  NodeHarness floor(node_registry(), "cloud.fit_plane",
                    "{model: perpendicular, axis: [0, 0, 1], distance_threshold_m: 0.006}");
  floor.feed("cloud", cloud);
  floor.run();
  const auto floors = floor.output<Planes>("planes");
  ASSERT_EQ(floors->size(), 1u);
  // Through the origin: oriented along the axis.
  EXPECT_GT((*floors)[0].coefficients[2], 0.9999);
  EXPECT_NEAR((*floors)[0].coefficients[3], 0.0, 0.001);
}

TEST(CloudFitPlane, ExtractsSeveralPlanesOneAfterAnother) {
  NodeHarness fit(
      node_registry(), "cloud.fit_plane",
      "{estimator: msac, distance_threshold_m: 0.006, max_planes: 3, min_inliers: 100}");
  fit.feed("cloud", share(floor_and_wall()));
  fit.run();
  const auto planes = fit.output<Planes>("planes");
  ASSERT_EQ(planes->size(), 2u) << "a third plane needs 100 inliers; none are left";
  EXPECT_LT(angle_deg((*planes)[0].coefficients.head<3>(), Eigen::Vector3d::UnitZ()), 0.5);
  EXPECT_LT(angle_deg((*planes)[1].coefficients.head<3>(), Eigen::Vector3d::UnitX()), 0.5);
  // The floor takes the few wall points within 6 mm of z = 0 (the wall starts at z = -1).
  EXPECT_GE((*planes)[0].inliers.size() + (*planes)[1].inliers.size(), 1790u);
  EXPECT_EQ(fit.output<CloudXYZ>("inliers")->size(),
            (*planes)[0].inliers.size() + (*planes)[1].inliers.size());
}

TEST(CloudFitPlane, FitsEachClusterOnItsOwn) {
  NodeHarness fit(node_registry(), "cloud.fit_plane", "{distance_threshold_m: 0.006}");
  const CloudXYZ cloud = floor_and_wall();
  Clusters clusters;
  clusters.indices.resize(2);
  for (int i = 0; i < 1200; ++i) clusters.indices[0].push_back(i);
  for (int i = 1200; i < 1800; ++i) clusters.indices[1].push_back(i);
  fit.feed("cloud", share(cloud)).feed("clusters", std::make_shared<const Clusters>(clusters));
  fit.run();
  const auto planes = fit.output<Planes>("planes");
  ASSERT_EQ(planes->size(), 2u);
  EXPECT_LT(angle_deg((*planes)[1].coefficients.head<3>(), Eigen::Vector3d::UnitX()), 0.5);
  for (int i : (*planes)[1].inliers) EXPECT_GE(i, 1200);  // only the wall cluster's points

  clusters.indices[0].push_back(5000);
  fit.feed("clusters", std::make_shared<const Clusters>(clusters));
  EXPECT_THROW(fit.run(), graph::NodeError);
}

TEST(CloudFitPlane, NaNEmptyAndTooSmallCloudsGiveNoPlane) {
  NodeHarness fit(node_registry(), "cloud.fit_plane", "{min_inliers: 1}");
  CloudXYZ nan_cloud(5, 1, pcl::PointXYZ(kNaN, kNaN, kNaN));
  nan_cloud.is_dense = false;
  CloudXYZ two_points;
  two_points.push_back(pcl::PointXYZ(0, 0, 0));
  two_points.push_back(pcl::PointXYZ(1, 0, 0));
  for (const CloudXYZ& cloud : {CloudXYZ(), nan_cloud, two_points}) {
    fit.feed("cloud", share(cloud));
    fit.run();
    EXPECT_TRUE(fit.output<Planes>("planes")->empty());
    EXPECT_TRUE(fit.output<CloudXYZ>("inliers")->empty());
    EXPECT_EQ(fit.output<CloudXYZ>("outliers")->size(),
              nan_cloud.size() == cloud.size() ? 0u : cloud.size());
  }
}

TEST(CloudFitPlane, SkipsNaNPointsAndKeepsThePointType) {
  std::mt19937 rng(11);
  CloudXYZ xyz;
  add_plane(xyz, Eigen::Vector3d::UnitZ(), -1.0, 200, kSigma, rng);  // z = 1
  CloudXYZI cloud;
  for (const auto& p : xyz) {
    pcl::PointXYZI q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.intensity = 5;
    cloud.push_back(q);
    q.x = q.y = q.z = kNaN;
    cloud.push_back(q);
  }
  cloud.is_dense = false;
  NodeHarness fit(node_registry(), "cloud.fit_plane", "{distance_threshold_m: 0.006}");
  fit.feed("cloud", share(cloud));
  fit.run();
  const auto planes = fit.output<Planes>("planes");
  ASSERT_EQ(planes->size(), 1u);
  for (int i : (*planes)[0].inliers) EXPECT_EQ(i % 2, 0);
  const auto inliers = fit.output<CloudXYZI>("inliers");
  ASSERT_FALSE(inliers->empty());
  EXPECT_EQ((*inliers)[0].intensity, 5.0f);
  // z = 1 with the origin below: the normal faces down, (0, 0, -1, 1).
  EXPECT_LT((*planes)[0].coefficients[2], -0.9999);
  EXPECT_NEAR((*planes)[0].coefficients[3], 1.0, 0.001);
}

// PROSAC draws its samples best-first. With normals, "best" is low curvature: 200 plane
// points (curvature 0) stored after 800 outliers (curvature 1) are found in 20 iterations,
// where RANSAC would need log(0.01) / log(1 - 0.2^3) = 573. Without normals the order is the
// input order, outliers first, and 20 iterations find no 200-point plane.
TEST(CloudFitPlane, ProsacSamplesFlatPointsFirstWhenTheCloudHasNormals) {
  std::mt19937 rng(21);
  CloudXYZ outliers, plane;
  add_outliers(outliers, 800, rng);
  add_plane(plane, Eigen::Vector3d::UnitZ(), 0.0, 200, kSigma, rng);
  CloudXYZINormal cloud;
  CloudXYZ xyz;
  auto append = [&](const pcl::PointXYZ& p, float curvature) {
    pcl::PointXYZINormal q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.intensity = 0;
    q.normal_x = q.normal_y = 0, q.normal_z = 1, q.curvature = curvature;
    cloud.push_back(q);
    xyz.push_back(p);
  };
  for (const auto& p : outliers) append(p, 1.0f);
  for (const auto& p : plane) append(p, 0.0f);
  const std::string params =
      "{estimator: prosac, max_iterations: 20, distance_threshold_m: 0.006, min_inliers: 150}";
  NodeHarness with_normals(node_registry(), "cloud.fit_plane", params);
  with_normals.feed("cloud", share(cloud));
  with_normals.run();
  const auto planes = with_normals.output<Planes>("planes");
  ASSERT_EQ(planes->size(), 1u);
  EXPECT_LT(angle_deg((*planes)[0].coefficients.head<3>(), Eigen::Vector3d::UnitZ()), 0.5);
  // The plane points (+-3 sigma keeps 99.7 %: about 0.5 of 200 miss, 5 or more with
  // probability 3e-4), and the few outliers that fall inside the +-6 mm band of z = 0
  // (12 mm / 3 m of the outlier box = 0.4 %, about 3 of 800).
  const auto& inliers = (*planes)[0].inliers;
  EXPECT_GE(std::count_if(inliers.begin(), inliers.end(), [](int i) { return i >= 800; }), 195);
  EXPECT_LE(std::count_if(inliers.begin(), inliers.end(), [](int i) { return i < 800; }), 10);

  NodeHarness input_order(node_registry(), "cloud.fit_plane", params);
  input_order.feed("cloud", share(xyz));
  input_order.run();
  EXPECT_TRUE(input_order.output<Planes>("planes")->empty());
}

// --- lines -----------------------------------------------------------------------------------

TEST(CloudFitLine, RecoversAVerticalEdgeAmongOutliers) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, kSigma);
  std::uniform_real_distribution<double> height(0.0, 2.0);
  CloudXYZ cloud;
  const Eigen::Vector3d foot(1.5, 0.4, 0.0);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = foot + Eigen::Vector3d(noise(rng), noise(rng), height(rng));
    cloud.push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                  static_cast<float>(p.z())));
  }
  add_outliers(cloud, 100, rng);
  for (const std::string estimator : {"ransac", "lmeds"}) {
    NodeHarness fit(node_registry(), "cloud.fit_line",
                    "{model: parallel, axis: [0, 0, 1], distance_threshold_m: 0.008, estimator: " +
                        estimator + "}");
    fit.feed("cloud", share(cloud));
    fit.run();
    const auto lines = fit.output<Lines>("lines");
    ASSERT_EQ(lines->size(), 1u) << estimator;
    const Line& line = (*lines)[0];
    // 300 points, 2 m long, sigma 2 mm: direction error ~ sigma / (0.6 m * sqrt(300)) = 0.01 deg.
    EXPECT_LT(angle_deg(line.direction, Eigen::Vector3d::UnitZ()), 0.3) << estimator;
    EXPECT_GT(line.direction.z(), 0) << "oriented along the axis";
    const Eigen::Vector3d offset = line.point - foot;
    EXPECT_LT((offset - offset.dot(line.direction) * line.direction).norm(), 0.002) << estimator;
    // Radial distance of 2D Gaussian noise: sigma * sqrt(-2 ln(1 - 0.9997...)) ~ 4 sigma = 8 mm
    // keeps ~98 %.
    EXPECT_GE(line.inliers.size(), 290u) << estimator;
  }
}

TEST(CloudFitLine, ParallelModelIgnoresAHorizontalLine) {
  CloudXYZ cloud;
  for (int i = 0; i < 200; ++i)
    cloud.push_back(pcl::PointXYZ(0.01f * static_cast<float>(i), 0, 0.5f));
  for (int i = 0; i < 50; ++i) cloud.push_back(pcl::PointXYZ(1, 1, 0.02f * static_cast<float>(i)));
  NodeHarness fit(node_registry(), "cloud.fit_line",
                  "{model: parallel, axis: [0, 0, 1], distance_threshold_m: 0.005}");
  fit.feed("cloud", share(cloud));
  fit.run();
  const auto lines = fit.output<Lines>("lines");
  ASSERT_EQ(lines->size(), 1u);
  EXPECT_EQ((*lines)[0].inliers.size(), 50u);
  EXPECT_LT(angle_deg((*lines)[0].direction, Eigen::Vector3d::UnitZ()), 0.01);

  NodeHarness empty(node_registry(), "cloud.fit_line");
  empty.feed("cloud", share(CloudXYZ()));
  empty.run();
  EXPECT_TRUE(empty.output<Lines>("lines")->empty());
}

TEST(CloudFitPlane, RejectsAZeroAxis) {
  EXPECT_THROW(NodeHarness(node_registry(), "cloud.fit_plane", "{axis: [0, 0, 0]}"),
               graph::NodeError);
  EXPECT_THROW(NodeHarness(node_registry(), "cloud.fit_plane", "{estimator: magsac}"),
               graph::ConfigError);
}

}  // namespace
}  // namespace lintel
