// One door measurement from one RGB-D frame (Kalman thesis, section 2.4): the depth inside the
// selected door box -> points -> voxel grid -> RANSAC plane -> outlier removal -> oriented
// bounding box -> door centre, normal, width, height and corners; the handle box -> the handle
// centre. Everything in the camera optical frame (z forward, x right, y down). The Kalman door
// tracker (fusion.door_tracker) turns it into world-frame measurements; fusion.measure_door
// exposes it as a node. PCL stays inside door_measurement.cpp.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::fusion {

struct MeasurementParams {
  double box_shrink = 0.0;         // fraction of the box trimmed on each side before cropping
  double min_depth = 0.05;         // m, depth returns outside [min_depth, max_depth] are ignored
  double max_depth = 6.0;          // m
  double voxel_size = 0.02;        // m
  double plane_threshold = 0.015;  // m, RANSAC inlier distance (tight, section 2.4.2)
  int ransac_iterations = 200;
  int ransac_sample = 2000;          // voxels the hypotheses are scored on (0: all)
  double min_inlier_fraction = 0.5;  // of the voxelised points; fewer -> frame skipped
  int min_inliers = 50;
  int outlier_neighbours = 20;  // statistical outlier removal (section 2.4.3)
  double outlier_stddev = 1.0;
  double handle_min_offset = 0.01;  // m in front of the leaf plane for handle points
  double handle_max_offset = 0.12;  // m
  double handle_front_band = 0.02;  // m: the handle's points this close to its front are its centre
  // Axial depth noise sigma(z) = a + b (z - z0)^2 (Nguyen et al. 2012; the thesis's 2.5.3):
  // a handle point must stand handle_sigmas sigmas off the leaf, so that noise on a bare leaf
  // is not taken for a handle, and at least handle_min_points must do so.
  double axial_sigma_a = 0.0012, axial_sigma_b = 0.0019, axial_sigma_z0 = 0.4;  // m, 1/m, m
  double handle_sigmas = 3.0;
  double plane_sigmas =
      1.5;  // the RANSAC threshold is at least this many sigmas at the crop's median depth
  int handle_min_points = 5;
  // World up expressed in the camera frame: the box's vertical axis is the in-plane direction
  // closest to it (height along it, width across). Zero -> the in-plane PCA axes instead (the
  // axis with the larger spread is taken as the height). The default suits a level camera.
  Eigen::Vector3d up{0.0, -1.0, 0.0};
  // Leaf edges (docs/fusion.md, "Measurement"): search each box side for the step between the
  // leaf plane and what surrounds it (casing, wall, gap, floor) instead of taking the extent
  // of the plane's points, which runs into a coplanar wall for a closed door (thesis 3.9.2).
  bool refine_edges = true;
  double edge_step = 0.01;     // m off the leaf plane that ends the leaf
  double edge_search = 0.15;   // fraction of the box size searched either side of a box side
  double border_margin = 3.0;  // px: a box closer than this to the image border is incomplete
};

struct DoorMeasurement {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();   // camera frame, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, pointing towards the camera
  double width = 0, height = 0;                       // m
  // Corners in the camera frame: top-left, top-right, bottom-right, bottom-left as seen from
  // the camera (y down = up in the world is -y).
  std::array<Eigen::Vector3d, 4> corners{};
  int inliers = 0;
  double inlier_fraction = 0;
  // True when the door box touches no image border (the whole leaf is in view), so the size
  // and centre can be trusted (thesis 3.5.1: door incompleteness).
  bool complete = false;
  // The handle centre in the camera frame, when a handle box was given and yielded points.
  std::optional<Eigen::Vector3d> handle;
  double range = 0;  // m, distance camera -> door centre (for the axial noise model)
  // How many of the 4 sides (left, right, top, bottom) were placed on a depth step; the others
  // are where the box side's ray meets the plane (refine_edges) or the plane points' extent.
  int edges_found = 0;
  // The handle fell back to where the handle box centre's ray meets the leaf plane (no points
  // stood handle_min_offset..handle_max_offset in front of it).
  bool handle_on_plane = false;
};

// Whether `box` reaches the border of a `width` x `height` image on `side` (0 left, 1 right,
// 2 top, 3 bottom), i.e. comes within `margin` px of it: what it holds may go on beyond.
inline bool box_cut(const Box& box, int side, int width, int height, double margin) {
  switch (side) {
    case 0:
      return box.x0 <= margin;
    case 1:
      return box.x1 >= width - margin;
    case 2:
      return box.y0 <= margin;
    default:
      return box.y1 >= height - margin;
  }
}

// `depth` registered to `camera` (same size). `handle_box` may be null. Returns nullopt and
// fills `why` (e.g. "142 of 600 points on the plane, below 0.5") when the frame must be
// skipped. Never throws on empty or NaN depth.
std::optional<DoorMeasurement> measure_door(const Depth& depth, const Camera& camera,
                                            const Box& door_box, const Box* handle_box,
                                            const MeasurementParams& params,
                                            std::string* why = nullptr);

}  // namespace lintel::fusion
