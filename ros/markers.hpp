// One frame of lintel results as RViz markers (docs/ros.md "Markers"). C++17 only: it names
// visualization_msgs types, so only lintel_ros17 and C++17 tests include it.
//
// The array opens with a DELETEALL marker, so each frame replaces the previous frame's markers
// instead of adding to them. Then, per kind, in its own namespace (ids 0, 1, ... per namespace):
//   doors           LINE_STRIP, the leaf outline closed (corner 0 repeated), state colour
//   door_normals    ARROW from the leaf centre along its normal
//   door_labels     TEXT_VIEW_FACING above the leaf: state and opening angle, "ajar 23°"
//   handles         SPHERE at each handle (the doors' handles, then the standalone ones)
//   handle_axes     ARROW from each handle along its axis
//   doorways        LINE_STRIP across the clear width, on the floor (the doorway's centre z)
//   doorway_labels  TEXT_VIEW_FACING "doorway 0.92 m"
// Every marker has the results' tf frame (results_tf_frame) and the frame's stamp.
#pragma once

#include <visualization_msgs/MarkerArray.h>
#include <Eigen/Core>
#include <array>
#include <string>

#include "ros/publisher.hpp"

namespace lintel::ros1 {

namespace marker_ns {
inline constexpr const char* kDoors = "doors";
inline constexpr const char* kDoorNormals = "door_normals";
inline constexpr const char* kDoorLabels = "door_labels";
inline constexpr const char* kHandles = "handles";
inline constexpr const char* kHandleAxes = "handle_axes";
inline constexpr const char* kDoorways = "doorways";
inline constexpr const char* kDoorwayLabels = "doorway_labels";
}  // namespace marker_ns

// Sizes of the drawing, metres.
struct MarkerStyle {
  double line_width_m = 0.03;
  double normal_length_m = 0.4;
  double handle_diameter_m = 0.06;
  double handle_axis_length_m = 0.15;
  double text_height_m = 0.15;
  double label_above_m = 0.15;  // door label: this far above the leaf's top
};

// RGBA in [0, 1]: closed red, ajar amber, open green (an unknown state grey); doorways cyan,
// handles yellow.
std::array<float, 4> state_colour(const std::string& state);

// "ajar 23°": the state and the opening angle rounded to whole degrees.
std::string door_label(const Door& door);

// The leaf's 4 corners: Door::corners when given, else the rectangle of width x height around
// the centre in the leaf plane (horizontal edge perpendicular to the normal and to z), in the
// order bottom-left, bottom-right, top-right, top-left as seen along -normal.
std::array<Eigen::Vector3d, 4> leaf_outline(const Door& door);

// The markers of one frame (a failed frame: the DELETEALL marker only). Throws
// std::invalid_argument when doors mix base- and world-frame coordinates.
visualization_msgs::MarkerArray results_markers(const FrameResults& results,
                                                const ResultFrames& frames,
                                                const MarkerStyle& style = {});

}  // namespace lintel::ros1
