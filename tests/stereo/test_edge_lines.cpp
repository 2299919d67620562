// The 3D edge-line steps of stereo.door_lines: RANSAC line fit with outliers, collinear
// merging, horizontal distance, diagonal checks (stereo_geometry.hpp).
#include <gtest/gtest.h>

#include <random>

#include "nodes/stereo/stereo_geometry.hpp"
#include "stereo_scenes.hpp"

namespace lintel::stereo {
namespace {

TEST(StereoEdgeLines, RansacFitsAVerticalLineDespiteOutliers) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.003);
  std::uniform_real_distribution<double> anywhere(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 70; ++i)
    points.emplace_back(1.5 + noise(rng), 0.45 + noise(rng), 0.4 + 0.02 * i);
  for (int i = 0; i < 30; ++i)  // 30 % outliers: background and foreground depth blunders
    points.emplace_back(1.5 + 2 * anywhere(rng), 0.45 + 0.3 * anywhere(rng), 1.0 + anywhere(rng));
  LineFitOptions options;
  options.inlier_m = 0.01;
  const auto line = fit_line_ransac(points, options);
  ASSERT_TRUE(line);
  EXPECT_LT(tilt_from_vertical(*line), 1.0 * 3.14159 / 180);
  EXPECT_NEAR(line->at_height(1.0).x(), 1.5, 0.005);
  EXPECT_NEAR(line->at_height(1.0).y(), 0.45, 0.005);
  EXPECT_GE(static_cast<int>(line->support.size()), 65);
  EXPECT_LE(static_cast<int>(line->support.size()), 75);
  EXPECT_NEAR(line->bottom().z(), 0.4, 0.02);
  EXPECT_NEAR(line->top().z(), 1.78, 0.02);

  // Mostly noise: no line.
  std::vector<Eigen::Vector3d> scatter;
  for (int i = 0; i < 60; ++i) scatter.emplace_back(anywhere(rng), anywhere(rng), anywhere(rng));
  EXPECT_FALSE(fit_line_ransac(scatter, options));
}

Line3D vertical_line(double x, double y, double z0, double z1) {
  std::vector<Eigen::Vector3d> points;
  for (double z = z0; z <= z1 + 1e-9; z += 0.05) points.emplace_back(x, y, z);
  return fit_line_least_squares(points, static_cast<int>(points.size()));
}

TEST(StereoEdgeLines, CollinearPiecesOfOneEdgeMergeAndOthersStay) {
  // One edge seen in two pieces (a gap where the Hough line broke), 1 cm apart in depth
  // noise; a second edge 0.9 m away.
  const std::vector<Line3D> lines{vertical_line(1.5, 0.45, 0.2, 0.8),
                                  vertical_line(1.51, 0.452, 1.1, 1.9),
                                  vertical_line(1.5, -0.45, 0.2, 1.9)};
  std::vector<std::vector<int>> members;
  const auto merged = merge_collinear(lines, 5 * 3.14159 / 180, 0.04, &members);
  ASSERT_EQ(merged.size(), 2u);
  ASSERT_EQ(members.size(), 2u);
  // Groups come best-supported first: the long far edge, then the two pieces.
  EXPECT_EQ(members[0], (std::vector<int>{2}));
  EXPECT_EQ(members[1], (std::vector<int>{0, 1}));
  EXPECT_NEAR(merged[1].bottom().z(), 0.2, 0.02);
  EXPECT_NEAR(merged[1].top().z(), 1.9, 0.02);
  EXPECT_NEAR(horizontal_distance(merged[0], merged[1], 1.0), 0.9, 0.01);

  // No chaining: lines 2 cm apart each, 6 cm end to end, are not all one edge.
  const std::vector<Line3D> chain{
      vertical_line(1.5, 0.45, 0.2, 1.9), vertical_line(1.5, 0.47, 0.2, 1.8),
      vertical_line(1.5, 0.49, 0.2, 1.7), vertical_line(1.5, 0.51, 0.2, 1.6)};
  EXPECT_GE(merge_collinear(chain, 5 * 3.14159 / 180, 0.025, nullptr).size(), 2u);
}

TEST(StereoEdgeLines, DiagonalsOfADoorExistAndOfAGapDoNot) {
  const StereoCamera rig = testing::atlas_rig();
  const std::array<Eigen::Vector3d, 4> quad{
      Eigen::Vector3d(1.5, 0.45, 0.5), Eigen::Vector3d(1.5, -0.45, 0.5),
      Eigen::Vector3d(1.5, -0.45, 1.5), Eigen::Vector3d(1.5, 0.45, 1.5)};
  const auto door = testing::render(rig, {{1.5, -5, 5, 0, 3}});
  const auto check = check_diagonals(quad, door.points, rig.left, 0.03, 20);
  EXPECT_EQ(check.samples, 40);
  EXPECT_EQ(check.in_view, 40);
  EXPECT_EQ(check.consistent, 40);
  const auto far_wall = testing::render(rig, {{4.0, -5, 5, 0, 3}});
  EXPECT_EQ(check_diagonals(quad, far_wall.points, rig.left, 0.03, 20).consistent, 0);
}

}  // namespace
}  // namespace lintel::stereo
