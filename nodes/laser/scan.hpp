// PCL-free view of one laser scan for the laser family's step functions (Rusu et al. 2009,
// "Laser-based Perception for Door and Handle Identification"): full-resolution points,
// optional intensity and the acquisition viewpoint v of eq. (1), all in the base frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace lintel::laser {

struct Scan {
  std::vector<Eigen::Vector3f> points;  // finite points only
  std::vector<float> intensity;         // one per point, or empty when the sensor has none
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
  bool has_intensity() const { return !intensity.empty(); }
};

// A vertical plane n . p + d = 0 with a horizontal unit normal n that points towards the
// viewpoint; `inliers` index the points it was fitted to.
struct VerticalPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double d = 0;
  std::vector<int> inliers;
  // In-plane horizontal axis u = z x n; (u, z) are the plane's 2D coordinates.
  Eigen::Vector3d u_axis() const { return Eigen::Vector3d::UnitZ().cross(normal); }
  double offset(const Eigen::Vector3d& p) const { return normal.dot(p) + d; }
  // The 3D point at plane coordinates (u, z) lying `offset` metres in front of the plane.
  Eigen::Vector3d at(double u, double z, double offset_m = 0) const {
    return u * u_axis() + z * Eigen::Vector3d::UnitZ() + (offset_m - d) * normal;
  }
};

}  // namespace lintel::laser

namespace lintel::graph {
struct Packet;
}

namespace lintel::laser {

// The finite points of a CloudXYZ / CloudXYZI / CloudXYZRGB packet (intensity only for
// XYZI; a cloud whose intensities are all NaN or all equal counts as having none).
// Throws graph::NodeError for other packets.
Scan scan_from_packet(const graph::Packet& packet, const Eigen::Vector3f& viewpoint);

}  // namespace lintel::laser
