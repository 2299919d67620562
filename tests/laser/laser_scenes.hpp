// Hand-made tilting-laser scans for the laser tests: rectangles sampled on a regular grid,
// range noise along the ray from the viewpoint (UTM-30: sigma 1 cm) and intensity =
// 4000 * reflectivity * cos(incidence), as the simulator's laser model (docs/sim.md).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "nodes/common/types.hpp"

namespace lintel::testing {

struct ScanBuilder {
  Eigen::Vector3d viewpoint{0, 0, 1.2};
  double range_sigma = 0.01;
  double spacing = 0.012;
  std::uint32_t seed = 7;
  // Points on the rectangle origin + a * u + b * v, a in [0, width], b in [0, height].
  void rect(CloudXYZI& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
            const Eigen::Vector3d& v, double width, double height, double reflectivity);
};

// A wall in the plane x = wall_x (facing the viewpoint at the origin) from y = -3 to 3, 0 to
// 2.5 m high, with a 0.9 x 2.0 m opening centred at y = 0 holding a leaf `leaf_offset`
// metres behind the wall face (negative: proud), rotated `angle_deg` about its hinge at
// y = +0.45 (push side), of reflectivity `leaf_reflectivity` (wall 0.85).
CloudXYZI door_scene(double wall_x, double leaf_offset, double leaf_reflectivity, double angle_deg,
                     bool with_handle);

}  // namespace lintel::testing
