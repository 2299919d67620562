// Step functions of the laser family on values and clouds with known answers: trimean and
// Chebyshev cut (section V), curvature (eq. 2), Euclidean clusters, the normals of eq. (1)
// and the vertical-plane fit (section IV).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "nodes/laser/door_candidates.hpp"
#include "nodes/laser/handle_detection.hpp"
#include "nodes/laser/surface.hpp"

namespace lintel::laser {
namespace {

TEST(Trimean, OfKnownValues) {
  // Quartiles of 1..9 are 3, 5, 7: (3 + 10 + 7) / 4.
  EXPECT_DOUBLE_EQ(trimean({9, 1, 2, 3, 4, 5, 6, 7, 8}), 5.0);
  EXPECT_DOUBLE_EQ(trimean({0, 0, 0, 100}), (0 + 0 + 25) / 4.0);
  EXPECT_DOUBLE_EQ(trimean({}), 0.0);
}

TEST(ChebyshevCut, SeparatesAFewFarOutliers) {
  std::mt19937 rng(1);
  std::normal_distribution<double> door(1000, 20);
  std::vector<double> values;
  for (int i = 0; i < 2000; ++i) values.push_back(door(rng));
  for (int i = 0; i < 15; ++i) values.push_back(1900);  // metal handle: far brighter
  const ChebyshevCut cut = chebyshev_cut(values, 7, 0.1);
  ASSERT_EQ(cut.counts.size(), 71u);
  EXPECT_EQ(cut.counts.front(), 2015);  // alpha 0: everything is outside mu +- 0
  for (std::size_t i = 1; i < cut.counts.size(); ++i) EXPECT_LE(cut.counts[i], cut.counts[i - 1]);
  int outliers_kept = 0, inliers_kept = 0;
  for (std::size_t i = 0; i < values.size(); ++i)
    (i >= 2000 ? outliers_kept : inliers_kept) += cut.outside[i];
  EXPECT_EQ(outliers_kept, 15);          // every handle point survives the cut
  EXPECT_LT(inliers_kept, 2000 * 0.35);  // and most door points do not
}

TEST(ChebyshevCut, ConstantChannelHasNoOutliers) {
  const ChebyshevCut cut = chebyshev_cut(std::vector<double>(50, 3.0), 7, 0.1);
  for (const char o : cut.outside) EXPECT_EQ(o, 0);
}

TEST(Curvature, PlaneIsFlatAndCornerIsNot) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) points.emplace_back(0.01f * i, 0.01f * j, 0.f);
  std::vector<int> all(points.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  for (const double c : surface_curvatures(points, all, all, 0.03)) EXPECT_NEAR(c, 0.0, 1e-6);
  // An isotropic blob has lambda0 = lambda1 = lambda2: curvature 1/3 (eq. 2's maximum).
  const Eigen::Matrix3d isotropic = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(plane_moments(isotropic).curvature, 1.0 / 3.0, 1e-12);
}

TEST(EuclideanClusters, SplitsAtTheTolerance) {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 10; ++i) points.emplace_back(0.05f * i, 0, 0);        // 0 .. 0.45
  for (int i = 0; i < 5; ++i) points.emplace_back(1.0f + 0.05f * i, 0, 0);  // gap of 0.55
  const auto clusters = euclidean_clusters(points, 0.06, 3);
  ASSERT_EQ(clusters.size(), 2u);
  EXPECT_EQ(clusters[0].size(), 10u);  // largest first
  EXPECT_EQ(clusters[1].size(), 5u);
  EXPECT_EQ(euclidean_clusters(points, 0.06, 6).size(), 1u);  // small cluster dropped
  EXPECT_TRUE(euclidean_clusters({}, 0.06, 1).empty());
}

TEST(VerticalSurfacePoints, KeepsWallDropsFloorAndOrientsTowardsViewpoint) {
  Scan scan;
  scan.viewpoint = Eigen::Vector3f(0, 0, 1.2);
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) {
      scan.points.emplace_back(2.0f, -0.5f + 0.01f * i, 0.5f + 0.01f * j);  // wall x = 2
      scan.points.emplace_back(0.5f + 0.01f * i, -0.5f + 0.01f * j, 0.0f);  // floor
    }
  const SurfacePoints surface = vertical_surface_points(scan, SurfaceParams{});
  ASSERT_FALSE(surface.points.empty());
  for (std::size_t i = 0; i < surface.points.size(); ++i) {
    EXPECT_NEAR(surface.points[i].x(), 2.0f, 1e-4);    // no floor voxel survives
    EXPECT_NEAR(surface.normals[i].x(), -1.0f, 1e-3);  // n . (v - p) > 0 (eq. 1)
  }
  EXPECT_TRUE(vertical_surface_points(Scan{}, SurfaceParams{}).points.empty());
}

TEST(VerticalPlanes, FindsWallAndAjarLeafInOneCluster) {
  // Wall x = 2 for y in [0, 2]; a leaf hinged at (2, 0) turned 20 degrees away.
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i <= 60; ++i)
    for (int k = 0; k <= 60; ++k) points.emplace_back(2.0f, 0.033f * i, 0.033f * k);
  const float a = 20.0f * 3.14159265f / 180.0f;
  for (int i = 1; i <= 27; ++i)
    for (int k = 0; k <= 60; ++k)
      points.emplace_back(2.0f + 0.033f * i * std::sin(a), -0.033f * i * std::cos(a), 0.033f * k);
  std::vector<int> cluster(points.size());
  for (std::size_t i = 0; i < cluster.size(); ++i) cluster[i] = static_cast<int>(i);
  const auto planes =
      fit_vertical_planes(points, cluster, Eigen::Vector3f(0, 0, 1.2), DoorParams{});
  ASSERT_GE(planes.size(), 2u);
  EXPECT_NEAR(planes[0].normal.x(), -1.0, 1e-3);  // leaf points near the hinge tilt it slightly
  EXPECT_NEAR(planes[0].offset(Eigen::Vector3d(2, 1, 1)), 0.0, 5e-3);
  const double leaf_angle =
      std::acos(std::abs(planes[1].normal.dot(planes[0].normal))) * 180 / 3.14159265358979;
  EXPECT_NEAR(leaf_angle, 20.0, 0.5);
}

}  // namespace
}  // namespace lintel::laser
