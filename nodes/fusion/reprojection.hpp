// Re-projective validation of the Kalman thesis (section 2.6): the door's corners (world frame)
// are moved into the camera with the current frame's odometry (T_world_base * T_base_camera,
// eq. 2.20-2.21), projected with the intrinsics (eq. 2.23-2.24) and approximated by their
// bounding rectangle, clipped to the image: the validation box the box selector compares the
// detections with.
//
// Points behind the camera: a pinhole projection maps a point and its mirror through the camera
// centre to the same pixel, so a door behind the robot (the thesis's 180 deg turn, Fig. 3.16)
// would otherwise give a box. The corner polygon is clipped against the near plane
// z = near_m before projecting (Sutherland-Hodgman against one plane): a door wholly behind it
// gives no box; a door partly behind it gives the box of its part in front, which reaches the
// image border on the side where the leaf passes beside the camera.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::fusion {

struct Reprojection {
  // The validation box (class "validation", score 1), clipped to the image; nullopt when no
  // part of the door is in front of the camera and inside the image.
  std::optional<Box> box;
  // Every corner is in front of the near plane and projects at least `margin_px` inside the
  // image: the whole leaf is in view (thesis 3.5.1, door incompleteness).
  bool corners_inside = false;
  std::vector<Eigen::Vector2d> pixels;  // the projected (clipped) polygon, for drawing and tests
};

// The corners of the door polygon in the camera frame, clipped to z >= near_m.
std::vector<Eigen::Vector3d> clip_near(const std::vector<Eigen::Vector3d>& polygon, double near_m);

// `corners_world` in any order around the leaf. T_world_camera = odometry * camera.T_base_camera.
Reprojection reproject(const std::array<Eigen::Vector3d, 4>& corners_world,
                       const Eigen::Isometry3d& T_world_camera, const Camera& camera,
                       double near_m = 0.05, double margin_px = 2.0);

}  // namespace lintel::fusion
