#include "laser_scenes.hpp"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

namespace lintel::testing {

void ScanBuilder::rect(CloudXYZI& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u,
                       const Eigen::Vector3d& v, double width, double height, double reflectivity) {
  std::mt19937 rng(seed++);
  std::normal_distribution<double> noise(0.0, range_sigma);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  for (double a = 0; a <= width + 1e-9; a += spacing) {
    for (double b = 0; b <= height + 1e-9; b += spacing) {
      const Eigen::Vector3d p = origin + a * u + b * v;
      const Eigen::Vector3d ray = (p - viewpoint).normalized();
      const Eigen::Vector3d q = p + noise(rng) * ray;
      pcl::PointXYZI point;
      point.x = static_cast<float>(q.x());
      point.y = static_cast<float>(q.y());
      point.z = static_cast<float>(q.z());
      point.intensity = static_cast<float>(4000.0 * reflectivity * std::abs(ray.dot(normal)));
      cloud.push_back(point);
    }
  }
}

CloudXYZI door_scene(double wall_x, double leaf_offset, double leaf_reflectivity, double angle_deg,
                     bool with_handle) {
  CloudXYZI cloud;
  ScanBuilder scan;
  const Eigen::Vector3d y = -Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  // Wall around the opening y in [-0.45, 0.45], z in [0, 2.0].
  scan.rect(cloud, {wall_x, 3.0, 0.03}, y, z, 2.55, 2.47, 0.85);    // y 3 .. 0.45
  scan.rect(cloud, {wall_x, -0.45, 0.03}, y, z, 2.55, 2.47, 0.85);  // y -0.45 .. -3
  scan.rect(cloud, {wall_x, 0.45, 2.0}, y, z, 0.9, 0.5, 0.85);      // above the opening
  const double angle = angle_deg * 3.14159265358979323846 / 180.0;
  // Leaf: hinge at y = +0.45, rotating away from the viewer (into +x).
  const Eigen::Vector3d hinge(wall_x + leaf_offset, 0.445, 0.03);
  const Eigen::Vector3d across(std::sin(angle), -std::cos(angle), 0);
  scan.rect(cloud, hinge, across, z, 0.89, 1.965, leaf_reflectivity);
  if (with_handle) {  // a lever 6 cm proud, 12 cm long at 0.95 m, near the free edge
    const Eigen::Vector3d toward_viewer(-std::cos(angle), -std::sin(angle), 0);
    const Eigen::Vector3d start = hinge + 0.7 * across + 0.06 * toward_viewer;
    ScanBuilder bar = scan;
    bar.spacing = 0.008;
    bar.rect(cloud, Eigen::Vector3d(start.x(), start.y(), 0.94), across, z, 0.12, 0.02, 0.95);
  }
  return cloud;
}

}  // namespace lintel::testing
