// Small hand-made scenes for the doorway tests and benchmark: oriented boxes ray-cast from a
// pinhole camera into an organised cloud in the base frame (x forward, y left, z up), with
// optional Gaussian range noise. Known geometry gives known doorways.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nodes/common/types.hpp"

namespace lintel::doorway::testing {

struct SceneBox {
  Eigen::Vector3d center;
  Eigen::Vector3d half_size;
  double yaw = 0;  // rad, about z
};

struct Camera {
  Eigen::Vector3d position{0, 0, 0.9};
  double yaw = 0;  // rad: the optical axis is (cos yaw, sin yaw, 0)
  int width = 640, height = 480;
  double focal_px = 525;
  double max_range_m = 8.0;
  double range_sigma_m = 0;
  std::uint32_t seed = 7;
};

// A wall along y (front face at x = wall_x, 0.12 m thick, 2.6 m high, y in [-4, 4]) with an
// opening y in [y0, y1], z in [0, 2.05].
std::vector<SceneBox> wall_with_opening(double wall_x, double y0, double y1);

// A door leaf 0.04 m thick and w wide hinged at (x, y) on the wall's back face side, opened by
// angle_rad (0: closed in the wall plane, pi/2: perpendicular, into the room), leaf running
// towards -y when closed.
SceneBox door_leaf(double hinge_x, double hinge_y, double w, double angle_rad);

// Organised width x height cloud in the base frame; NaN where no box is hit within range.
CloudXYZ render(const std::vector<SceneBox>& boxes, const Camera& camera);

// The same points without NaN, shuffled: an unorganised cloud.
CloudXYZ unorganised(const CloudXYZ& cloud, std::uint32_t seed);

}  // namespace lintel::doorway::testing
