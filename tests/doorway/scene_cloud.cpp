#include "scene_cloud.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace lintel::doorway::testing {

std::vector<SceneBox> wall_with_opening(double wall_x, double y0, double y1) {
  const double t = 0.06, top = 2.6, head = 2.05, x = wall_x + t;
  return {
      {{x, 0.5 * (y1 + 4.0), top / 2}, {t, 0.5 * (4.0 - y1), top / 2}},  // left of it
      {{x, 0.5 * (y0 - 4.0), top / 2}, {t, 0.5 * (y0 + 4.0), top / 2}},  // right
      {{x, 0.5 * (y0 + y1), 0.5 * (head + top)}, {t, 0.5 * (y1 - y0), 0.5 * (top - head)}},  // head
  };
}

SceneBox door_leaf(double hinge_x, double hinge_y, double w, double angle_rad) {
  // Closed: along -y from the hinge; opening rotates the free edge towards +x (into the room).
  const Eigen::Vector2d along(std::sin(angle_rad), -std::cos(angle_rad));
  const Eigen::Vector2d c = Eigen::Vector2d(hinge_x, hinge_y) + 0.5 * w * along;
  SceneBox leaf;
  leaf.center = {c.x(), c.y(), 1.02};
  leaf.half_size = {0.02, 0.5 * w, 1.0};
  leaf.yaw = std::atan2(along.y(), along.x()) - M_PI / 2;  // box local y runs along the leaf
  return leaf;
}

namespace {

// Slab test in the box frame; returns the entry distance or +inf.
double hit(const SceneBox& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d o = R.transpose() * (origin - box.center);
  const Eigen::Vector3d d = R.transpose() * dir;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (std::abs(o[a]) > box.half_size[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (-box.half_size[a] - o[a]) / d[a], tb = (box.half_size[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

CloudXYZ render(const std::vector<SceneBox>& boxes, const Camera& camera) {
  CloudXYZ cloud(static_cast<std::uint32_t>(camera.width),
                 static_cast<std::uint32_t>(camera.height));
  cloud.is_dense = false;
  std::mt19937 rng(camera.seed);
  std::normal_distribution<double> noise(0.0, camera.range_sigma_m);
  const double c = std::cos(camera.yaw), s = std::sin(camera.yaw);
  const double cx = 0.5 * (camera.width - 1), cy = 0.5 * (camera.height - 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < camera.height; ++r) {
    for (int col = 0; col < camera.width; ++col) {
      const double right = (col - cx) / camera.focal_px, down = (r - cy) / camera.focal_px;
      // Camera looks along (c, s, 0); its right is (s, -c, 0), down is -z.
      const Eigen::Vector3d dir = Eigen::Vector3d(c + right * s, s - right * c, -down).normalized();
      double best = std::numeric_limits<double>::infinity();
      for (const SceneBox& box : boxes) best = std::min(best, hit(box, camera.position, dir));
      // Range along the optical axis is what a depth camera measures; stay with the ray.
      auto& p = cloud.at(static_cast<std::size_t>(col), static_cast<std::size_t>(r));
      if (!std::isfinite(best) || best > camera.max_range_m) {
        p.x = p.y = p.z = nan;
        continue;
      }
      if (camera.range_sigma_m > 0) best += noise(rng);
      const Eigen::Vector3d q = camera.position + best * dir;
      p.x = static_cast<float>(q.x());
      p.y = static_cast<float>(q.y());
      p.z = static_cast<float>(q.z());
    }
  }
  return cloud;
}

CloudXYZ unorganised(const CloudXYZ& cloud, std::uint32_t seed) {
  CloudXYZ out;
  for (const auto& p : cloud)
    if (std::isfinite(p.x)) out.push_back(p);
  std::mt19937 rng(seed);
  std::shuffle(out.points.begin(), out.points.end(), rng);
  return out;
}

}  // namespace lintel::doorway::testing
