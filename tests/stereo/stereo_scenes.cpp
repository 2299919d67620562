#include "stereo_scenes.hpp"

#include <cmath>
#include <limits>
#include <random>

#include "nodes/common/types.hpp"

namespace lintel::stereo::testing {

StereoCamera atlas_rig() {
  StereoCamera rig;
  rig.left.fx = rig.left.fy = 400;
  rig.left.cx = 319.5;
  rig.left.cy = 239.5;
  rig.left.width = 640;
  rig.left.height = 480;
  rig.left.known = true;
  rig.left.T_base_camera = pose_from_xyz_rpy_deg({0, 0, 1.0, -90, 0, -90});
  rig.baseline = 0.12;
  return rig;
}

Disparity render(const StereoCamera& rig, const std::vector<Panel>& panels, double sigma_m,
                 unsigned seed) {
  const Camera& c = rig.left;
  Disparity out;
  out.points.create(c.height, c.width, CV_32FC3);
  out.disparity.create(c.height, c.width, CV_32F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const Eigen::Vector3d origin = c.T_base_camera.translation();
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3d ray_camera((u - c.cx) / c.fx, (v - c.cy) / c.fy, 1.0);
      const Eigen::Vector3d ray = c.T_base_camera.linear() * ray_camera;
      double best = std::numeric_limits<double>::infinity();
      for (const Panel& p : panels) {
        if (std::abs(ray.x()) < 1e-9) continue;
        const double s = (p.x - origin.x()) / ray.x();
        if (s <= 0 || s >= best) continue;
        const Eigen::Vector3d hit = origin + s * ray;
        if (hit.y() < p.y0 || hit.y() > p.y1 || hit.z() < p.z0 || hit.z() > p.z1) continue;
        best = s;
      }
      if (!std::isfinite(best)) {
        out.points.at<cv::Vec3f>(v, u) = cv::Vec3f(nan, nan, nan);
        out.disparity.at<float>(v, u) = nan;
        continue;
      }
      double z = best;  // ray_camera has z = 1, so the ray parameter is the optical depth
      z += sigma_m * z * z * noise(rng);
      const Eigen::Vector3d p = ray_camera * z;
      out.points.at<cv::Vec3f>(v, u) = cv::Vec3f(
          static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      out.disparity.at<float>(v, u) = static_cast<float>(c.fx * rig.baseline / z);
    }
  return out;
}

Segment2D vertical_segment(const StereoCamera& rig, double x, double y, double z_bottom,
                           double z_top) {
  const Camera& c = rig.left;
  const Eigen::Isometry3d T_camera_base = c.T_base_camera.inverse();
  auto pixel = [&](double z) {
    const Eigen::Vector3d p = T_camera_base * Eigen::Vector3d(x, y, z);
    return Eigen::Vector2d(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
  };
  Segment2D s{pixel(z_top), pixel(z_bottom)};
  // Clip to the image rows (the line is vertical in the image for this level camera).
  const double margin = 2;
  auto clip = [&](Eigen::Vector2d& e) { e.y() = std::clamp(e.y(), margin, c.height - 1 - margin); };
  clip(s.a);
  clip(s.b);
  return s;
}

std::vector<Panel> wall_with_door(double wall_x, double width, double centre_y, double inset_m) {
  const double y0 = centre_y - width / 2, y1 = centre_y + width / 2;
  return {
      {wall_x, -10, y0, 0, 2.6},            // wall left of the door (from the camera: +y)
      {wall_x, y1, 10, 0, 2.6},             // wall on the other side
      {wall_x, y0, y1, 2.05, 2.6},          // wall above the door
      {wall_x + inset_m, y0, y1, 0, 2.05},  // the leaf, set back
  };
}

}  // namespace lintel::stereo::testing
