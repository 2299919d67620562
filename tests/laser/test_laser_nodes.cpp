// laser.doors, laser.handles and laser.merge_scans through NodeHarness on hand-made scans:
// a leaf inset 3 cm in its wall, a leaf flush with its wall told apart only by a 6%
// reflectivity step (Table I c/d), a wall strip that looks like a door but is not (Table
// I a), a leaf ajar by 20 degrees touching its wall at the hinge, handles with and without
// intensity, and NaN / empty input.
// Tolerances: door edges are quantised to the 4 cm cells of the plane decomposition, so
// width within 2 cells (8 cm) and centre within 1 cell; the handle within the caging-grasp
// limits of section VI (3 cm vertical, 3.5 cm lateral).
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "graph/testing.hpp"
#include "laser_scenes.hpp"
#include "nodes/common/results.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::door_scene;
using testing::node_registry;

std::shared_ptr<const CloudXYZI> share(CloudXYZI cloud) {
  return std::make_shared<const CloudXYZI>(std::move(cloud));
}

Doors run_doors(CloudXYZI cloud, const std::string& params = "{viewpoint: [0, 0, 1.2]}") {
  NodeHarness doors(node_registry(), "laser.doors", params);
  doors.feed("cloud", share(std::move(cloud)));
  doors.run();
  return *doors.output<Doors>("doors");
}

void expect_door_at_origin(const Doors& doors, double x) {
  ASSERT_FALSE(doors.empty());
  const Door& door = doors.front();
  EXPECT_NEAR(door.width, 0.89, 0.08);
  EXPECT_NEAR(door.height, 1.995, 0.08);
  EXPECT_NEAR(door.center.y(), 0.0, 0.04);
  EXPECT_NEAR(door.center.z(), 1.0, 0.04);
  EXPECT_NEAR(door.center.x(), x, 0.03);
  EXPECT_NEAR(std::abs(door.normal.x()), 1.0, 0.01);
  EXPECT_EQ(door.corners.size(), 4u);
}

TEST(LaserDoors, FindsLeafInsetInItsWall) {
  const Doors doors = run_doors(door_scene(2.0, 0.03, 0.5, 0, false));
  expect_door_at_origin(doors, 2.03);
  EXPECT_EQ(doors.size(), 1u);
  EXPECT_EQ(doors.front().state, "closed");
}

TEST(LaserDoors, FindsFlushLeafByItsReflectivityStep) {
  // Same plane as the wall; white door 0.80 against white wall 0.85 (the sim's materials).
  const Doors doors = run_doors(door_scene(2.0, 0.0, 0.80, 0, false));
  expect_door_at_origin(doors, 2.0);
  EXPECT_EQ(doors.size(), 1u);
}

TEST(LaserDoors, FlushLeafWithoutAnyDifferenceIsNoDoor) {
  // Geometry and reflectivity indistinguishable from the wall: nothing to find.
  EXPECT_TRUE(run_doors(door_scene(2.0, 0.0, 0.85, 0, false)).empty());
}

TEST(LaserDoors, FindsLeafAjarTwentyDegreesWithItsAngle) {
  const Doors doors = run_doors(door_scene(2.0, 0.0, 0.5, 20, false));
  ASSERT_FALSE(doors.empty());
  const Door& door = doors.front();
  EXPECT_EQ(door.state, "ajar");
  EXPECT_NEAR(door.angle_deg, 20.0, 3.0);
  EXPECT_NEAR(door.width, 0.89, 0.1);
  // Leaf centre: 0.445 m from the hinge (2, 0.445) along the turned leaf.
  const double a = 20.0 * 3.14159265358979 / 180.0;
  EXPECT_NEAR(door.center.x(), 2.0 + 0.445 * std::sin(a), 0.05);
  EXPECT_NEAR(door.center.y(), 0.445 - 0.445 * std::cos(a), 0.05);
}

TEST(LaserDoors, FindsDoorInASparseSweep) {
  // One scan line every 18 cm (3 deg tilt steps at 3.5 m, laser_sparse_handle): no 9 cm voxel
  // neighbourhood holds two lines, so the voxel pass must coarsen itself.
  CloudXYZI sparse;
  for (const auto& p : door_scene(2.0, 0.03, 0.5, 0, false))
    if (std::fmod(p.z, 0.18f) < 0.012f) sparse.push_back(p);
  const Doors doors = run_doors(sparse);
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_NEAR(doors.front().width, 0.89, 0.08);
  EXPECT_NEAR(doors.front().center.y(), 0.0, 0.04);
  EXPECT_NEAR(doors.front().center.x(), 2.03, 0.03);
}

TEST(LaserDoors, NaNAndEmptyCloudsGiveNoDoors) {
  EXPECT_TRUE(run_doors(CloudXYZI{}).empty());
  CloudXYZI nan_cloud;
  pcl::PointXYZI p;
  p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  p.intensity = 1;
  for (int i = 0; i < 100; ++i) nan_cloud.push_back(p);
  EXPECT_TRUE(run_doors(nan_cloud).empty());
}

TEST(LaserDoors, RejectsInvertedWidthLimits) {
  EXPECT_THROW(NodeHarness(node_registry(), "laser.doors", "{min_width_m: 1.5, max_width_m: 1.0}"),
               graph::NodeError);
}

Handles run_handles(const CloudXYZI& cloud, const Doors& doors, Doors* doors_out = nullptr) {
  NodeHarness handles(node_registry(), "laser.handles");
  handles.feed("cloud", share(cloud));
  handles.feed("doors", std::make_shared<const Doors>(doors));
  handles.run();
  if (doors_out) *doors_out = *handles.output<Doors>("doors");
  return *handles.output<Handles>("handles");
}

TEST(LaserHandles, FindsLeverWithinCagingTolerance) {
  const CloudXYZI cloud = door_scene(2.0, 0.03, 0.5, 0, true);
  const Doors doors = run_doors(cloud);
  ASSERT_FALSE(doors.empty());
  Doors with_handles;
  const Handles handles = run_handles(cloud, doors, &with_handles);
  ASSERT_EQ(handles.size(), 1u);
  ASSERT_TRUE(with_handles.front().handle.has_value());
  // Lever centre: 0.76 m from the hinge at y = 0.445, bar 0.94-0.96 m high.
  EXPECT_NEAR(handles[0].position.z(), 0.95, 0.03);
  EXPECT_NEAR(handles[0].position.y(), 0.445 - 0.76, 0.035);
  EXPECT_GE(handles[0].score, 0.5);  // intensity was used
  EXPECT_EQ(handles[0].cue, "intensity");
  EXPECT_GT(handles[0].points, 0);
  EXPECT_NEAR(std::abs(handles[0].axis.y()), 1.0, 0.01);
}

TEST(LaserHandles, FallsBackToPlaneOffsetWithoutIntensity) {
  CloudXYZI cloud = door_scene(2.0, 0.03, 0.5, 0, true);
  const Doors doors = run_doors(cloud);
  for (auto& p : cloud) p.intensity = 0;  // a sensor without intensity
  const Handles handles = run_handles(cloud, doors);
  ASSERT_EQ(handles.size(), 1u);
  EXPECT_LT(handles[0].score, 0.5);  // says: no intensity
  EXPECT_EQ(handles[0].cue, "geometry");
  EXPECT_NEAR(handles[0].position.z(), 0.95, 0.03);
  EXPECT_NEAR(handles[0].position.y(), 0.445 - 0.76, 0.035);
}

TEST(LaserHandles, FallsBackToPlaneOffsetWhenIntensityDoesNotStandOut) {
  // Leaf as reflective as the lever (0.95): intensity cannot separate them (section VII).
  const CloudXYZI cloud = door_scene(2.0, 0.03, 0.95, 0, true);
  const Handles handles = run_handles(cloud, run_doors(cloud));
  ASSERT_EQ(handles.size(), 1u);
  EXPECT_LT(handles[0].score, 0.5);
  EXPECT_NEAR(handles[0].position.z(), 0.95, 0.03);
  EXPECT_NEAR(handles[0].position.y(), 0.445 - 0.76, 0.035);
}

TEST(LaserHandles, DoorWithoutHandleGivesNone) {
  const CloudXYZI cloud = door_scene(2.0, 0.03, 0.5, 0, false);
  EXPECT_TRUE(run_handles(cloud, run_doors(cloud)).empty());
  EXPECT_TRUE(run_handles(CloudXYZI{}, Doors{}).empty());
}

TEST(LaserMergeScans, ConcatenatesTheLastScans) {
  NodeHarness merge(node_registry(), "laser.merge_scans", "{scans: 2}");
  for (int frame = 0; frame < 3; ++frame) {
    CloudXYZI cloud;
    for (int i = 0; i <= frame; ++i) cloud.push_back(pcl::PointXYZI(static_cast<float>(frame)));
    merge.feed("cloud", share(cloud));
    merge.run();
  }
  const auto out = merge.output<CloudXYZI>("cloud");
  EXPECT_EQ(out->size(), 2u + 3u);  // frames 1 and 2
}

}  // namespace
}  // namespace lintel
