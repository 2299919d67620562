// Robot poses (T_base_ee from forward kinematics), one per view.
// CSV: header `frame,x,y,z,qx,qy,qz,qw` (what `lintel sim` writes as robot_poses.csv);
// YAML: `poses: [{xyz: [x, y, z], quat_xyzw: [qx, qy, qz, qw]} | {xyz, rpy_deg: [r, p, y]}]`.
// Translations are metres; a file whose translations look like millimetres is refused.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace lintel::calibration {

std::vector<Eigen::Isometry3d> load_robot_poses(const std::string& path);

// Throws CalibrationError when translations look like millimetres (any |t| > 10 m) or a
// quaternion is not unit length; `where` names the source in the message.
void check_robot_units(const std::vector<Eigen::Isometry3d>& poses, const std::string& where);

}  // namespace lintel::calibration
