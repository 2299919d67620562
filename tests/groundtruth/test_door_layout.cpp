// The door tag layout reader: placements from each corner, and every bad input names file:line.
#include <gtest/gtest.h>

#include "groundtruth/door_layout.hpp"
#include "tests/helpers.hpp"

namespace lintel::groundtruth {
namespace {

const char* kGood = R"(door: {id: d1, width: 0.9, height: 2.0, hinge: right}
tags:
  - {id: 0, size: 0.1, from: bottom_left, offset: [0.1, 0.1]}
  - {id: 1, size: 0.1, from: top_right, offset: [0.1, 0.2], rotate_deg: 90}
frame_tags:
  - {id: 9, size: 0.1, from: bottom_right, offset: [-0.2, 1.0], z: 0.02}
)";

std::string error_of(const std::string& yaml) {
  const testing::TempDir dir;
  try {
    read_door_layout(dir.write("layout.yaml", yaml));
  } catch (const TagError& e) {
    return e.what();
  }
  return "";
}

TEST(DoorLayout, PlacesTagsFromTheNamedCorner) {
  const testing::TempDir dir;
  const DoorTagLayout layout = read_door_layout(dir.write("layout.yaml", kGood));
  EXPECT_EQ(layout.door_id, "d1");
  ASSERT_EQ(layout.tags.size(), 2u);
  EXPECT_TRUE(layout.tags[0].center.isApprox(Eigen::Vector3d(0.1, 0.1, 0)));
  EXPECT_TRUE(layout.tags[1].center.isApprox(Eigen::Vector3d(0.8, 1.8, 0)));
  EXPECT_TRUE(layout.frame_tags[0].center.isApprox(Eigen::Vector3d(1.1, 1.0, 0.02)));
  // Corner 0 of an upright tag is its bottom-left as seen facing the face.
  EXPECT_TRUE(layout.tags[0].corners_door()[0].isApprox(Eigen::Vector3d(0.05, 0.05, 0)));
  EXPECT_TRUE(layout.tags[0].corners_door()[2].isApprox(Eigen::Vector3d(0.15, 0.15, 0)));
  // rotate_deg 90: the bottom-left corner moves to the bottom-right of the square.
  EXPECT_TRUE(layout.tags[1].corners_door()[0].isApprox(Eigen::Vector3d(0.85, 1.75, 0)));
  // Right hinge: groundtruth.json corners start at the hinge-bottom corner (x = width).
  EXPECT_TRUE(layout.door_corners()[0].isApprox(Eigen::Vector3d(0.9, 0, 0)));
  EXPECT_TRUE(layout.door_corners()[2].isApprox(Eigen::Vector3d(0, 2.0, 0)));
}

TEST(DoorLayout, BadInputsAreErrorsWithFileAndLine) {
  std::string e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 0.1, from: bottom_left, offset: "
      "[0.1, 0.1], colour: red}\n");
  EXPECT_NE(e.find("layout.yaml:3: unknown key 'colour'"), std::string::npos) << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 0.1, from: bottom_left, offset: "
      "[0.1, 0.1]}\n"
      "  - {id: 0, size: 0.1, from: top_left, offset: [0.1, 0.1]}\n");
  EXPECT_NE(e.find("layout.yaml:4: tag id 0 is used twice (first on line 3)"), std::string::npos)
      << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 120, from: bottom_left, offset: "
      "[0.1, 0.1]}\n");
  EXPECT_NE(e.find("layout.yaml:3: tag size is 120"), std::string::npos) << e;
  EXPECT_NE(e.find("millimetres"), std::string::npos) << e;
  e = error_of(
      "door: {width: 900, height: 2000}\ntags:\n  - {id: 0, size: 0.1, from: bottom_left, offset: "
      "[0.1, 0.1]}\n");
  EXPECT_NE(e.find("layout.yaml:1: door width is 900"), std::string::npos) << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 0.1, from: middle, offset: [0.1, "
      "0.1]}\n");
  EXPECT_NE(e.find("layout.yaml:3: tag from must be"), std::string::npos) << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 0.2, from: bottom_left, offset: "
      "[0.05, 0.1]}\n");
  EXPECT_NE(e.find("does not fit on the"), std::string::npos) << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\nfamily: tag99\ntags:\n  - {id: 0, size: 0.1, from: "
      "bottom_left, offset: [0.1, 0.1]}\n");
  EXPECT_NE(e.find("layout.yaml:2: unknown AprilTag family 'tag99'"), std::string::npos) << e;
  e = error_of("door: {width: 0.9, height: 2.0}\ntags: []\n");
  EXPECT_NE(e.find("non-empty 'tags'"), std::string::npos) << e;
  e = error_of(
      "door: {width: 0.9, height: 2.0}\ntags:\n  - {id: 0, size: 0.1, from: bottom_left, offset: "
      "[0.1, 0.1]}\nsmoothing: 3\n");
  EXPECT_NE(e.find("layout.yaml:4: unknown key 'smoothing'"), std::string::npos) << e;
}

}  // namespace
}  // namespace lintel::groundtruth
