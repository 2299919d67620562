#include "nodes/fusion/reprojection.hpp"

#include <algorithm>
#include <limits>

namespace lintel::fusion {

std::vector<Eigen::Vector3d> clip_near(const std::vector<Eigen::Vector3d>& polygon, double near_m) {
  std::vector<Eigen::Vector3d> out;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = polygon[i];
    const Eigen::Vector3d& b = polygon[(i + 1) % n];
    const bool a_in = a.z() >= near_m, b_in = b.z() >= near_m;
    if (a_in) out.push_back(a);
    if (a_in != b_in) {  // the edge crosses the near plane: keep the crossing point
      const double t = (near_m - a.z()) / (b.z() - a.z());
      out.push_back(a + t * (b - a));
    }
  }
  return out;
}

Reprojection reproject(const std::array<Eigen::Vector3d, 4>& corners_world,
                       const Eigen::Isometry3d& T_world_camera, const Camera& camera, double near_m,
                       double margin_px) {
  Reprojection result;
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  std::vector<Eigen::Vector3d> in_camera;
  for (const auto& c : corners_world) in_camera.push_back(T_camera_world * c);

  const double w = camera.width, h = camera.height;
  result.corners_inside =
      std::all_of(in_camera.begin(), in_camera.end(), [&](const Eigen::Vector3d& p) {
        if (p.z() < near_m) return false;
        const auto px = project(camera, p);
        return px && px->x() >= margin_px && px->y() >= margin_px && px->x() <= w - 1 - margin_px &&
               px->y() <= h - 1 - margin_px;
      });

  const std::vector<Eigen::Vector3d> clipped = clip_near(in_camera, near_m);
  if (clipped.size() < 3) return result;  // wholly behind the camera: no box, not a mirrored one
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& p : clipped) {
    const auto px = project(camera, p);
    if (!px) continue;
    result.pixels.push_back(*px);
    x0 = std::min(x0, px->x());
    y0 = std::min(y0, px->y());
    x1 = std::max(x1, px->x());
    y1 = std::max(y1, px->y());
  }
  if (result.pixels.size() < 3) return result;
  // The rectangle approximation (step 4), clipped to the image's pixel area [0, w] x [0, h].
  x0 = std::max(x0, 0.0);
  y0 = std::max(y0, 0.0);
  x1 = std::min(x1, w);
  y1 = std::min(y1, h);
  if (x1 - x0 < 1.0 || y1 - y0 < 1.0) return result;  // outside the image
  Box box;
  box.class_name = "validation";
  box.x0 = x0;
  box.y0 = y0;
  box.x1 = x1;
  box.y1 = y1;
  box.score = 1.0;
  result.box = box;
  return result;
}

}  // namespace lintel::fusion
