// RViz markers of one frame (ros/markers.hpp, docs/ros.md "Markers"): DELETEALL first, door
// outlines from the corners or the rectangle, labels with state and angle, state colours,
// handles, doorway strips on the floor, the results' tf frame. C++17 (ROS message types).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ros/markers.hpp"

namespace lintel::ros1 {
namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

Door closed_door() {
  Door door;
  door.center = {3.0, 0.5, 1.0};
  door.normal = {-1, 0, 0};
  door.width = 0.9;
  door.height = 2.0;
  door.corners = {{3, 0.05, 0}, {3, 0.95, 0}, {3, 0.95, 2}, {3, 0.05, 2}};
  door.state = "closed";
  door.angle_deg = 0;
  door.score = 0.9;
  return door;
}

Door ajar_door() {
  Door door;
  door.center = {2.0, -1.0, 1.0};
  door.normal = Eigen::Vector3d(-1, 0.4, 0).normalized();
  door.width = 0.8;
  door.height = 2.0;
  door.state = "ajar";
  door.angle_deg = 23.4;
  door.score = 0.7;
  door.handle = Handle{{1.9, -0.7, 1.0}, {0, 1, 0}, 0.6, "geometry", 40, std::nullopt, ""};
  door.world_frame = true;
  return door;
}

FrameResults frame_of(const Doors* doors, const Doorways* doorways = nullptr,
                      const Handles* handles = nullptr) {
  FrameResults results;
  results.frame.frame = 12;
  results.frame.t = 1234.5;
  results.frame.source = "/points@1234.5";
  results.doors = doors;
  results.doorways = doorways;
  results.handles = handles;
  return results;
}

std::vector<const Marker*> in_namespace(const MarkerArray& array, const std::string& ns) {
  std::vector<const Marker*> out;
  for (const Marker& marker : array.markers)
    if (marker.ns == ns && marker.action == Marker::ADD) out.push_back(&marker);
  return out;
}

Eigen::Vector3d vec(const geometry_msgs::Point& p) {
  return {p.x, p.y, p.z};
}

void expect_colour(const Marker& marker, const std::array<float, 4>& rgba) {
  EXPECT_FLOAT_EQ(marker.color.r, rgba[0]);
  EXPECT_FLOAT_EQ(marker.color.g, rgba[1]);
  EXPECT_FLOAT_EQ(marker.color.b, rgba[2]);
  EXPECT_FLOAT_EQ(marker.color.a, rgba[3]);
}

TEST(Markers, ClosedDoorOutlineIsItsCornersClosedAfterADeleteAll) {
  const Doors doors{closed_door()};
  const MarkerArray array = results_markers(frame_of(&doors), ResultFrames{});
  ASSERT_FALSE(array.markers.empty());
  EXPECT_EQ(array.markers[0].action, Marker::DELETEALL);
  for (std::size_t i = 1; i < array.markers.size(); ++i)
    EXPECT_EQ(array.markers[i].action, Marker::ADD) << i;

  const auto leaves = in_namespace(array, marker_ns::kDoors);
  ASSERT_EQ(leaves.size(), 1u);
  const Marker& leaf = *leaves[0];
  EXPECT_EQ(leaf.type, Marker::LINE_STRIP);
  ASSERT_EQ(leaf.points.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_TRUE(vec(leaf.points[i]).isApprox(doors[0].corners[i % 4])) << i;
  expect_colour(leaf, state_colour("closed"));
  EXPECT_GT(leaf.scale.x, 0);

  const auto labels = in_namespace(array, marker_ns::kDoorLabels);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0]->type, Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(labels[0]->text, "closed 0\u00b0");
  EXPECT_GT(labels[0]->pose.position.z, 2.0);  // above the leaf's top

  // Every marker in the base frame (no door in the world frame), at the frame's stamp.
  for (const Marker& marker : array.markers) {
    EXPECT_EQ(marker.header.frame_id, "base_link");
    EXPECT_DOUBLE_EQ(marker.header.stamp.toSec(), 1234.5);
    EXPECT_DOUBLE_EQ(marker.pose.orientation.w, 1.0);
  }
  EXPECT_TRUE(in_namespace(array, marker_ns::kHandles).empty());
}

TEST(Markers, AjarDoorWithoutCornersIsTheRectangleAroundItsCentre) {
  const Doors doors{ajar_door()};
  ResultFrames frames;
  frames.world_frame = "map";
  const MarkerArray array = results_markers(frame_of(&doors), frames);
  EXPECT_EQ(array.markers[0].action, Marker::DELETEALL);
  EXPECT_EQ(array.markers[0].header.frame_id, "map");

  const auto leaves = in_namespace(array, marker_ns::kDoors);
  ASSERT_EQ(leaves.size(), 1u);
  const auto& points = leaves[0]->points;
  ASSERT_EQ(points.size(), 5u);
  EXPECT_TRUE(vec(points[4]).isApprox(vec(points[0])));
  const Door& door = doors[0];
  // Bottom edge as wide as the door and on its bottom, side edge as tall; all in the leaf plane.
  EXPECT_NEAR((vec(points[1]) - vec(points[0])).norm(), door.width, 1e-9);
  EXPECT_NEAR((vec(points[2]) - vec(points[1])).norm(), door.height, 1e-9);
  EXPECT_NEAR(points[0].z, door.center.z() - door.height / 2, 1e-9);
  EXPECT_NEAR(points[2].z, door.center.z() + door.height / 2, 1e-9);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR((vec(points[i]) - door.center).dot(door.normal), 0.0, 1e-9) << i;
    sum += vec(points[i]);
  }
  EXPECT_TRUE((sum / 4).isApprox(door.center));
  // Seen from the front (along -normal), corner 1 is right of corner 0.
  const Eigen::Vector3d right = (-door.normal).cross(Eigen::Vector3d::UnitZ());
  EXPECT_GT((vec(points[1]) - vec(points[0])).dot(right), 0);
  expect_colour(*leaves[0], state_colour("ajar"));

  const auto labels = in_namespace(array, marker_ns::kDoorLabels);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_NE(labels[0]->text.find("ajar"), std::string::npos);
  EXPECT_NE(labels[0]->text.find("23\u00b0"), std::string::npos) << labels[0]->text;

  const auto normals = in_namespace(array, marker_ns::kDoorNormals);
  ASSERT_EQ(normals.size(), 1u);
  EXPECT_EQ(normals[0]->type, Marker::ARROW);
  ASSERT_EQ(normals[0]->points.size(), 2u);
  EXPECT_TRUE(vec(normals[0]->points[0]).isApprox(door.center));
  const Eigen::Vector3d along = vec(normals[0]->points[1]) - door.center;
  EXPECT_NEAR(along.normalized().dot(door.normal), 1.0, 1e-9);

  const auto handles = in_namespace(array, marker_ns::kHandles);
  ASSERT_EQ(handles.size(), 1u);
  EXPECT_EQ(handles[0]->type, Marker::SPHERE);
  EXPECT_TRUE(Eigen::Vector3d(handles[0]->pose.position.x, handles[0]->pose.position.y,
                              handles[0]->pose.position.z)
                  .isApprox(door.handle->position));
  const auto axes = in_namespace(array, marker_ns::kHandleAxes);
  ASSERT_EQ(axes.size(), 1u);
  EXPECT_GT((vec(axes[0]->points[1]) - vec(axes[0]->points[0])).dot(door.handle->axis), 0);
}

TEST(Markers, ColoursDifferPerState) {
  EXPECT_NE(state_colour("closed"), state_colour("ajar"));
  EXPECT_NE(state_colour("ajar"), state_colour("open"));
  EXPECT_NE(state_colour("open"), state_colour("closed"));
  Door open = closed_door();
  open.state = "open";
  open.angle_deg = 87.6;
  EXPECT_EQ(door_label(open), "open 88\u00b0");
}

TEST(Markers, DoorwayIsAStripOnTheFloorAcrossItsWidth) {
  Doorway doorway;
  doorway.center = {4.0, 1.0, 0.0};
  doorway.normal = Eigen::Vector3d(1, 1, 0).normalized();
  doorway.width = 0.92;
  const Doorways doorways{doorway};
  const MarkerArray array = results_markers(frame_of(nullptr, &doorways), ResultFrames{});
  EXPECT_EQ(array.markers[0].action, Marker::DELETEALL);
  const auto strips = in_namespace(array, marker_ns::kDoorways);
  ASSERT_EQ(strips.size(), 1u);
  EXPECT_EQ(strips[0]->type, Marker::LINE_STRIP);
  ASSERT_EQ(strips[0]->points.size(), 2u);
  const Eigen::Vector3d a = vec(strips[0]->points[0]), b = vec(strips[0]->points[1]);
  EXPECT_DOUBLE_EQ(a.z(), 0.0);
  EXPECT_DOUBLE_EQ(b.z(), 0.0);
  EXPECT_NEAR((b - a).norm(), 0.92, 1e-9);
  EXPECT_NEAR((b - a).dot(doorway.normal), 0.0, 1e-9);  // across the opening
  EXPECT_TRUE(((a + b) / 2).isApprox(doorway.center));
  const auto labels = in_namespace(array, marker_ns::kDoorwayLabels);
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0]->text, "doorway 0.92 m");
  EXPECT_TRUE(in_namespace(array, marker_ns::kDoors).empty());
}

TEST(Markers, IdsCountPerNamespaceAndStandaloneHandlesFollowTheDoors) {
  const Doors doors{closed_door(), ajar_door()};
  Doors base_doors = doors;
  base_doors[1].world_frame = false;
  const Handles handles{Handle{{1, 2, 1}, {0, 0, 1}, 0.5, "", 0, std::nullopt, ""}};
  const MarkerArray array =
      results_markers(frame_of(&base_doors, nullptr, &handles), ResultFrames{});
  const auto leaves = in_namespace(array, marker_ns::kDoors);
  ASSERT_EQ(leaves.size(), 2u);
  EXPECT_EQ(leaves[0]->id, 0);
  EXPECT_EQ(leaves[1]->id, 1);
  const auto spheres = in_namespace(array, marker_ns::kHandles);
  ASSERT_EQ(spheres.size(), 2u);  // the ajar door's, then the standalone one
  EXPECT_EQ(spheres[0]->id, 0);
  EXPECT_EQ(spheres[1]->id, 1);
  EXPECT_DOUBLE_EQ(spheres[1]->pose.position.y, 2.0);
}

TEST(Markers, FailedFrameOnlyClears) {
  FrameResults failed = frame_of(nullptr);
  failed.error = "node 'crop' failed";
  const MarkerArray array = results_markers(failed, ResultFrames{});
  ASSERT_EQ(array.markers.size(), 1u);
  EXPECT_EQ(array.markers[0].action, Marker::DELETEALL);
}

TEST(Markers, DoorsMixingFramesAreRefused) {
  Doors doors{closed_door(), ajar_door()};  // base, world
  EXPECT_THROW(results_markers(frame_of(&doors), ResultFrames{}), std::invalid_argument);
}

}  // namespace
}  // namespace lintel::ros1
