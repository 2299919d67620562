#include "nodes/common/image_types.hpp"

LINTEL_DEFINE_PORT_TYPE(lintel::Image, "Image", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Depth, "Depth", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Camera, "Camera", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::StereoCamera, "StereoCamera", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Segments2D, "Segments2D", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::DoorCandidates2D, "DoorCandidates2D", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Disparity, "Disparity", nullptr)

namespace lintel {

std::optional<Eigen::Vector2d> project(const Camera& camera, const Eigen::Vector3d& p) {
  if (p.z() <= 1e-3) return std::nullopt;
  return Eigen::Vector2d(camera.fx * p.x() / p.z() + camera.cx,
                         camera.fy * p.y() / p.z() + camera.cy);
}

Eigen::Vector3d back_project(const Camera& camera, const Eigen::Vector2d& pixel, double z) {
  return {(pixel.x() - camera.cx) * z / camera.fx, (pixel.y() - camera.cy) * z / camera.fy, z};
}

}  // namespace lintel
