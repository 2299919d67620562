// Robot trajectories of a scenario and the odometry a wheel encoder would report along them.
// Poses are planar (x, y, yaw) base poses in the scene frame; the base frame is x forward,
// y left, z up with the floor at z = 0.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace lintel::sim {

struct PlanarPose {
  double x = 0, y = 0, yaw_deg = 0;
};

struct TrajectorySpec {
  // static | approach | lateral | turn | waypoints: keyframes visited at equal frame spacing
  // (linear interpolation of x, y, yaw). grid: one viewpoint per (offset, distance) cell.
  std::string type = "static";
  std::vector<PlanarPose> keyframes{PlanarPose{}};
  std::optional<Eigen::Vector2d> look_at;  // yaw faces this point (overrides keyframe yaw)

  // grid (wheelchair paper Table I): viewpoints on a circle of `distance` around `target`, at
  // `offset_deg` from the outward wall normal `normal_deg`, each held for frames_per_cell frames.
  struct Cell {
    double offset_deg = 0, distance = 2;
  };
  std::vector<Cell> cells;
  Eigen::Vector2d target = Eigen::Vector2d::Zero();
  double normal_deg = 180;
  int frames_per_cell = 15;

  int natural_frames() const {  // frames a grid needs; 0 for keyframe trajectories
    return type == "grid" ? static_cast<int>(cells.size()) * frames_per_cell : 0;
  }
};

// Odometry drift as a random walk: each step of d metres adds N(0, sigma^2 d) to x and y
// (in the base frame of the step) and to yaw.
struct OdometrySpec {
  double x_sigma_per_sqrt_m = 0.005;
  double y_sigma_per_sqrt_m = 0.005;
  double yaw_sigma_deg_per_sqrt_m = 0.2;
};

// T_scene_base at frame index `frame` (fractional for motion blur) of a `frames`-frame run.
Eigen::Isometry3d base_pose(const TrajectorySpec& spec, double frame, int frames);

// Odometry T_world_base per frame: identity at frame 0, then truth increments with drift.
std::vector<Eigen::Isometry3d> drifting_odometry(const std::vector<Eigen::Isometry3d>& truth,
                                                 const OdometrySpec& spec, std::uint64_t seed);

}  // namespace lintel::sim
