#include "nodes/common/types.hpp"

#include <stdexcept>

#include "nodes/common/results.hpp"

template <>
const lintel::graph::PortType& lintel::graph::port_type<lintel::AnyCloud>() {
  static const PortType tag{"Cloud", nullptr, true};
  return tag;
}

LINTEL_DEFINE_PORT_TYPE(lintel::CloudXYZ, "CloudXYZ", &port_type<lintel::AnyCloud>())
LINTEL_DEFINE_PORT_TYPE(lintel::CloudXYZI, "CloudXYZI", &port_type<lintel::AnyCloud>())
LINTEL_DEFINE_PORT_TYPE(lintel::CloudXYZRGB, "CloudXYZRGB", &port_type<lintel::AnyCloud>())
LINTEL_DEFINE_PORT_TYPE(lintel::CloudXYZINormal, "CloudXYZINormal", &port_type<lintel::AnyCloud>())
LINTEL_DEFINE_PORT_TYPE(lintel::Pose, "Pose", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Doors, "Doors", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Doorways, "Doorways", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Handles, "Handles", nullptr)
LINTEL_DEFINE_PORT_TYPE(lintel::Boxes, "Boxes", nullptr)

namespace lintel {

Eigen::Isometry3d pose_from_xyz_rpy_deg(const std::vector<double>& v) {
  if (v.size() != 6)
    throw std::invalid_argument(
        "a pose needs 6 numbers [x, y, z, roll_deg, pitch_deg, yaw_deg], got " +
        std::to_string(v.size()));
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(v[5] * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4] * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3] * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

}  // namespace lintel
