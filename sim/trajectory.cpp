#include "sim/trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "sim/rng.hpp"

namespace lintel::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Eigen::Isometry3d planar(double x, double y, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

}  // namespace

Eigen::Isometry3d base_pose(const TrajectorySpec& spec, double frame, int frames) {
  if (spec.type == "grid" && !spec.cells.empty()) {
    const int index = std::max(0, static_cast<int>(std::floor(frame)));
    const auto& cell =
        spec.cells[static_cast<std::size_t>(index / spec.frames_per_cell) % spec.cells.size()];
    const double angle = (spec.normal_deg + cell.offset_deg) * kDeg;
    const Eigen::Vector2d p =
        spec.target + cell.distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d to_target = spec.target - p;
    return planar(p.x(), p.y(), std::atan2(to_target.y(), to_target.x()));
  }
  const auto& keys = spec.keyframes;
  PlanarPose pose = keys.front();
  if (keys.size() > 1 && frames > 1) {
    const double s =
        std::clamp(frame / (frames - 1), 0.0, 1.0) * static_cast<double>(keys.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(s), keys.size() - 2);
    const double f = s - static_cast<double>(i);
    const PlanarPose& a = keys[i];
    const PlanarPose& b = keys[i + 1];
    pose = {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.yaw_deg + f * (b.yaw_deg - a.yaw_deg)};
  }
  double yaw = pose.yaw_deg * kDeg;
  if (spec.look_at) yaw = std::atan2(spec.look_at->y() - pose.y, spec.look_at->x() - pose.x);
  return planar(pose.x, pose.y, yaw);
}

std::vector<Eigen::Isometry3d> drifting_odometry(const std::vector<Eigen::Isometry3d>& truth,
                                                 const OdometrySpec& spec, std::uint64_t seed) {
  std::vector<Eigen::Isometry3d> odometry;
  if (truth.empty()) return odometry;
  Rng rng(stream_seed(seed, 0, kOdometryStream));
  odometry.push_back(Eigen::Isometry3d::Identity());
  for (std::size_t k = 1; k < truth.size(); ++k) {
    const Eigen::Isometry3d step = truth[k - 1].inverse() * truth[k];
    const double root_d = std::sqrt(step.translation().head<2>().norm());
    // Drawn in separate statements: argument evaluation order is unspecified in C++.
    const double dx = rng.normal(spec.x_sigma_per_sqrt_m * root_d);
    const double dy = rng.normal(spec.y_sigma_per_sqrt_m * root_d);
    const double dyaw = rng.normal(spec.yaw_sigma_deg_per_sqrt_m * root_d) * kDeg;
    const Eigen::Isometry3d noise = planar(dx, dy, dyaw);
    odometry.push_back(odometry.back() * step * noise);
  }
  return odometry;
}

}  // namespace lintel::sim
