// Detections in the results schema (docs/formats.md). Coordinates are in the base frame,
// or the world frame when odometry is given.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "graph/types.hpp"

namespace lintel {

struct Handle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double score = 0;
  // What singled the handle out: "intensity" (laser intensity and curvature) or "geometry"
  // (curvature and offset from the leaf, e.g. depth cameras without intensity); empty when the
  // detector does not say. `points`: the points the handle was fitted to (0: not given).
  std::string cue;
  int points = 0;
  // The handle frame's rotation into the results frame, when the detector measures it
  // (detect.handle_heatmap: x along the lever, so `axis` = orientation * x); written as
  // "orientation": [qx, qy, qz, qw].
  std::optional<Eigen::Quaterniond> orientation;
  // The side a lever's free end points to, seen from the camera ("left" | "right"; the lever
  // turns down about the spindle from there); empty when not measured (knobs, laser handles).
  std::string side;
};

// Attributes of a door candidate (laser paper, section IV: A = width, height, min/max,
// area, inliers, edge heights), in the leaf plane: u horizontal along the leaf, z up.
struct DoorAttributes {
  double u_min = 0, u_max = 0, z_min = 0, z_max = 0;  // m
  double area_m2 = 0;
  int inliers = 0;
  double left_edge_height = 0, right_edge_height = 0;  // m of each vertical edge seen
  bool wall_seen = false;  // the opening angle was measured against the wall's plane
};

// What a door tracker (fusion.door_tracker, docs/fusion.md "Tracker") says about its target
// in this frame: the results extension `doors[].track` (docs/formats.md).
struct DoorTrack {
  std::string status = "init";    // init | updated | predicted | suspended | lost
  std::optional<double> iou;      // selected detection vs validation box; none: no such pair
  int measurements = 0;           // measurements the filter has taken so far
  std::string strategy;           // conservative | bold | aggressive | dummy
  std::string hinge = "unknown";  // left | right | unknown (as seen from the front)
  bool complete = false;          // the whole leaf was in view this frame
  std::vector<std::string> updated_blocks;  // "door", "handle": updated this frame
  std::vector<std::string> gated_blocks;    // refused by the innovation gate this frame
  Eigen::Vector3d handle_in_door = Eigen::Vector3d::Zero();  // m: normal, lateral, up
  bool handle_known = false;
};

struct Door {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
  double height = 0;
  std::vector<Eigen::Vector3d> corners;  // 4 corners, or empty when unknown
  std::string state = "closed";          // closed | ajar | open
  double angle_deg = 0;
  double score = 0;
  std::optional<Handle> handle;
  std::optional<DoorAttributes> attributes;  // detectors that measure them (laser.doors)
  std::optional<DoorTrack> track;            // trackers (fusion.door_tracker)
  // Coordinates in the world frame (odometry applied) rather than the base frame; the results
  // line says which (`frame_id`), so that `lintel eval` does not move world results again.
  bool world_frame = false;
  // Whether the measurement saw the door whole along its width (both side edges in view) and
  // its height (top and bottom); none: the detector does not say. Along a dimension not seen
  // whole the size and the centre are estimates (a prior, or the tracker's state), not data.
  std::optional<bool> width_seen, height_seen;
};

struct Doorway {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // on the floor
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
  double score = 0;
};

struct Box {
  std::string class_name;                 // door | handle
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels
  double score = 0;
};

// Intersection over union of two pixel boxes; 0 when they do not overlap or either is empty.
inline double iou(const Box& a, const Box& b) {
  const double w = std::min(a.x1, b.x1) - std::max(a.x0, b.x0);
  const double h = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
  if (w <= 0 || h <= 0) return 0.0;
  const double overlap = w * h;
  const double joint = (a.x1 - a.x0) * (a.y1 - a.y0) + (b.x1 - b.x0) * (b.y1 - b.y0) - overlap;
  return joint > 0 ? overlap / joint : 0.0;
}

using Doors = std::vector<Door>;
using Doorways = std::vector<Doorway>;
using Handles = std::vector<Handle>;
using Boxes = std::vector<Box>;

}  // namespace lintel

LINTEL_DECLARE_PORT_TYPE(lintel::Doors);
LINTEL_DECLARE_PORT_TYPE(lintel::Doorways);
LINTEL_DECLARE_PORT_TYPE(lintel::Handles);
LINTEL_DECLARE_PORT_TYPE(lintel::Boxes);
