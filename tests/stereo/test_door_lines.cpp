// stereo.door_lines on ray-cast point images of the Atlas-like rig: a door in a wall is found
// with its width, normal and height; width gating at +-5 cm; a Hough edge broken in two is one
// edge; two poles with nothing between them fail the diagonal check; bad input is refused.
#include <gtest/gtest.h>

#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "stereo_scenes.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::stereo {
namespace {

using graph::NodeHarness;
using lintel::testing::node_registry;
using testing::atlas_rig;
using testing::share;
using testing::vertical_segment;

struct Run {
  std::shared_ptr<const Doors> doors;
  std::shared_ptr<const DoorCandidates2D> candidates;
};

Run run(const std::vector<testing::Panel>& scene, const Segments2D& vertical,
        const std::string& params = "{}", double sigma_m = 0.002) {
  const StereoCamera rig = atlas_rig();
  NodeHarness node(node_registry(), "stereo.door_lines", params);
  node.feed("vertical", share(vertical))
      .feed("disparity", share(testing::render(rig, scene, sigma_m)))
      .feed("stereo", share(rig));
  node.run();
  return {node.output<Doors>("doors"), node.output<DoorCandidates2D>("candidates")};
}

// The two leaf edges of a door `width` wide at wall_x (leaf set back 2 cm).
Segments2D door_edges(double wall_x, double width, double centre_y = 0) {
  const StereoCamera rig = atlas_rig();
  return {vertical_segment(rig, wall_x + 0.02, centre_y + width / 2, 0, 2.05),
          vertical_segment(rig, wall_x + 0.02, centre_y - width / 2, 0, 2.05)};
}

TEST(StereoDoorLines, FindsTheDoorOfAWallWithItsGeometry) {
  const auto scene = testing::wall_with_door(1.5, 0.9, 0.1);
  const auto result = run(scene, door_edges(1.5, 0.9, 0.1));
  ASSERT_EQ(result.doors->size(), 1u);
  ASSERT_EQ(result.candidates->size(), 1u);
  const Door& door = result.doors->front();
  EXPECT_NEAR(door.width, 0.9, 0.02);
  EXPECT_NEAR(door.center.x(), 1.52, 0.03);
  EXPECT_NEAR(door.center.y(), 0.1, 0.02);
  EXPECT_NEAR(door.height, 2.05, 1e-9);  // top not in view at 1.5 m: the nominal height
  EXPECT_NEAR(door.center.z(), 2.05 / 2, 0.03);
  EXPECT_LT(door.normal.x(), -0.99);  // facing the camera
  ASSERT_EQ(door.corners.size(), 4u);
  EXPECT_NEAR(door.corners[0].y(), 0.55, 0.02);  // bottom-left as seen = +y
  EXPECT_NEAR(door.corners[0].z(), 0.0, 1e-9);
  EXPECT_GT(door.score, 0.9);
  // The candidate's left edge is the one on the image's left.
  EXPECT_LT(result.candidates->front().left.a.x(), result.candidates->front().right.a.x());
}

TEST(StereoDoorLines, KeepsPairsOnlyWithinFiveCentimetresOfTheDoorWidth) {
  const std::string params = "{min_width_m: 0.9, max_width_m: 0.9, width_tolerance_m: 0.05}";
  EXPECT_EQ(run(testing::wall_with_door(1.5, 0.935), door_edges(1.5, 0.935), params).doors->size(),
            1u);
  EXPECT_EQ(run(testing::wall_with_door(1.5, 0.865), door_edges(1.5, 0.865), params).doors->size(),
            1u);
  EXPECT_EQ(run(testing::wall_with_door(1.5, 0.965), door_edges(1.5, 0.965), params).doors->size(),
            0u);
  EXPECT_EQ(run(testing::wall_with_door(1.5, 0.835), door_edges(1.5, 0.835), params).doors->size(),
            0u);
}

TEST(StereoDoorLines, MergesAnEdgeBrokenInTwoIntoOne) {
  const StereoCamera rig = atlas_rig();
  Segments2D edges = door_edges(1.5, 0.9);
  // The left edge as two Hough pieces with a gap, plus a duplicate 1 px beside one of them.
  const Segment2D whole = edges[0];
  const Eigen::Vector2d at40 = whole.a + 0.4 * (whole.b - whole.a);
  const Eigen::Vector2d at55 = whole.a + 0.55 * (whole.b - whole.a);
  Segments2D broken{{whole.a, at40},
                    {at55, whole.b},
                    {whole.a + Eigen::Vector2d(1, 0), at40 + Eigen::Vector2d(1, 0)},
                    edges[1]};
  const auto result = run(testing::wall_with_door(1.5, 0.9), broken);
  ASSERT_EQ(result.doors->size(), 1u);
  EXPECT_NEAR(result.doors->front().width, 0.9, 0.02);
  // The candidate's left edge spans both pieces.
  const Segment2D& left = result.candidates->front().left;
  EXPECT_NEAR(left.a.y(), whole.a.y(), 1.0);
  EXPECT_NEAR(left.b.y(), whole.b.y(), 1.0);
}

TEST(StereoDoorLines, DiagonalCheckRejectsTwoPolesWithNoDoorBetween) {
  // Two 6 cm poles 0.9 m apart (inner faces) at 1.5 m, the room wall 4 m away behind them.
  const std::vector<testing::Panel> poles{
      {1.5, 0.45, 0.51, 0, 2.2}, {1.5, -0.51, -0.45, 0, 2.2}, {4.0, -10, 10, 0, 3}};
  const StereoCamera rig = atlas_rig();
  const Segments2D edges{vertical_segment(rig, 1.5, 0.45, 0, 2.2),
                         vertical_segment(rig, 1.5, -0.45, 0, 2.2)};
  EXPECT_EQ(run(poles, edges).doors->size(), 0u);
  // Without the check the pair passes every other test: the check is what rejects it.
  EXPECT_EQ(run(poles, edges, "{min_diagonal_fraction: 0}").doors->size(), 1u);
  // Between the poles a door: accepted.
  std::vector<testing::Panel> with_door = poles;
  with_door.push_back({1.52, -0.45, 0.45, 0, 2.05});
  EXPECT_EQ(run(with_door, edges).doors->size(), 1u);
}

TEST(StereoDoorLines, LeafAndCasingEdgesOfOneDoorGiveOneDoor) {
  // Casing edges 7 cm outside the leaf edges (1.04 m apart, inside the width range too).
  const StereoCamera rig = atlas_rig();
  Segments2D edges = door_edges(1.5, 0.9);
  edges.push_back(vertical_segment(rig, 1.5, 0.52, 0, 2.12));
  edges.push_back(vertical_segment(rig, 1.5, -0.52, 0, 2.12));
  const auto result = run(testing::wall_with_door(1.5, 0.9), edges);
  ASSERT_EQ(result.doors->size(), 1u);
  EXPECT_NEAR(result.doors->front().width, 0.9, 0.02);
}

TEST(StereoDoorLines, RefusesAMapWithoutPointsAndBadParams) {
  const StereoCamera rig = atlas_rig();
  NodeHarness node(node_registry(), "stereo.door_lines");
  Disparity no_points;
  no_points.disparity = cv::Mat(480, 640, CV_32F, cv::Scalar(10));
  node.feed("vertical", share(Segments2D{}))
      .feed("disparity", share(no_points))
      .feed("stereo", share(rig));
  EXPECT_THROW(node.run(), graph::NodeError);
  EXPECT_THROW(
      NodeHarness(node_registry(), "stereo.door_lines", "{min_width_m: 1.2, max_width_m: 0.9}"),
      graph::NodeError);
  // Empty inputs are fine: no doors.
  EXPECT_TRUE(run(testing::wall_with_door(1.5, 0.9), {}).doors->empty());
}

}  // namespace
}  // namespace lintel::stereo
