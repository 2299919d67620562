// Door tag layout (docs/groundtruth.md, "Layout YAML"): where AprilTags are stuck on a door leaf,
// and optionally on its frame or wall, measured with a tape from the leaf's corners (thesis
// section 3.4: tags along the borders and corners, redundant so a missed tag costs nothing).
//
// Door frame: origin at the bottom-left corner of the tagged leaf face as seen facing it, x to the
// right along the bottom edge, y up, z out of the face. With `hinge: left` this is the hinge-bottom
// corner with x towards the latch. Frame tags are given in the same frame with the door closed.
//
// The reader is strict: unknown keys, duplicate ids, sizes or lengths that look like millimetres,
// tags that do not fit on the leaf are errors with file:line.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "groundtruth/tag_detector.hpp"

namespace lintel::groundtruth {

struct LayoutTag {
  int id = 0;
  double size = 0;                                   // black border outer edge, m
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // tag centre in the door frame
  double rotate_deg = 0;                             // counter-clockwise as seen facing the face
  bool on_frame = false;  // frame/wall tag (closed reference), not on the leaf
  int line = 0;           // 1-based line in the layout file
  Eigen::Isometry3d T_door_tag = Eigen::Isometry3d::Identity();  // tag frame of apriltag_pose.h

  std::array<Eigen::Vector3d, 4> corners_door() const;  // detector order, door frame
};

struct DoorTagLayout {
  std::filesystem::path file;
  std::string door_id = "door0";
  std::string family = "tag36h11";
  std::string sensor = "color";  // dataset camera the tags are seen by
  double width = 0, height = 0;  // leaf, m
  std::string hinge = "left";    // left | right, seen facing the tagged face
  std::vector<LayoutTag> tags;   // on the leaf
  std::vector<LayoutTag> frame_tags;
  TagDetectorParams detector;
  int smoothing_window = 5;  // frames (odd), see docs/groundtruth.md "Smoothing"

  const LayoutTag* find(int id) const;  // leaf or frame tag
  // Leaf corners in the door frame, groundtruth.json order: hinge-bottom, latch-bottom,
  // latch-top, hinge-top.
  std::array<Eigen::Vector3d, 4> door_corners() const;
};

DoorTagLayout read_door_layout(const std::filesystem::path& file);  // throws TagError

}  // namespace lintel::groundtruth
