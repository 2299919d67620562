// The result YAML of `lintel calibrate` (docs/calibration.md), written atomically.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "calibration/config.hpp"
#include "graph/atomic_file.hpp"

namespace lintel::calibration {
namespace {

void write_pose(std::ostream& out, const std::string& name, const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Quaterniond qp = q.w() < 0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
  // R = Rz(yaw) Ry(pitch) Rx(roll), as the simulator's and sensor.yaml's rpy_deg.
  const Eigen::Matrix3d R = pose.linear();
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double d = 180.0 / M_PI;
  const Eigen::Vector3d t = pose.translation();
  out << name << ":\n"
      << std::setprecision(6) << std::fixed << "  xyz: [" << t.x() << ", " << t.y() << ", " << t.z()
      << "]\n"
      << std::setprecision(7) << "  quat_xyzw: [" << qp.x() << ", " << qp.y() << ", " << qp.z()
      << ", " << qp.w() << "]\n"
      << std::setprecision(4) << "  rpy_deg: [" << roll * d << ", " << pitch * d << ", " << yaw * d
      << "]\n";
  out.unsetf(std::ios::floatfield);
}

}  // namespace

std::string result_yaml(const CalibrationResult& r, const CalibrationConfig& config) {
  std::ostringstream out;
  const bool in_hand = r.mode == Mode::kEyeInHand;
  out << "# lintel calibrate: hand-eye calibration result\n"
      << "format: lintel-calibration\nversion: 1\n"
      << "mode: " << to_string(r.mode) << "\n";
  write_pose(out, in_hand ? "T_ee_camera" : "T_base_camera", r.transform);
  write_pose(out, in_hand ? "T_base_board" : "T_ee_board", r.target);
  write_pose(out, "initial", r.initial);
  out << "initial_method: " << to_string(r.initial_method) << "\n";
  out << std::setprecision(6);
  out << "sigma: {rotation_deg: " << r.sigma_rotation_deg
      << ", translation_mm: " << r.sigma_translation_mm
      << ", valid: " << (r.covariance_ok ? "true" : "false") << "}\n";
  out << "# 6x6, rows/cols: rotation perturbation in the camera frame (rad, 3), translation (m, "
         "3)\n"
      << "covariance:\n";
  out << std::setprecision(6) << std::scientific;
  for (int i = 0; i < 6; ++i) {
    out << "  - [";
    for (int j = 0; j < 6; ++j) out << (j ? ", " : "") << r.covariance(i, j);
    out << "]\n";
  }
  out.unsetf(std::ios::floatfield);
  out << std::setprecision(6);
  out << "rms_px: " << r.rms_px << "\npixel_sigma: " << r.pixel_sigma << "\n"
      << "robot_corrections_rms: {rotation_deg: " << r.robot_correction_rms_deg
      << ", translation_mm: " << r.robot_correction_rms_mm << "}\n"
      << "iterations: " << r.iterations << "\n";
  const CameraIntrinsics& K = r.intrinsics;
  out << "intrinsics: {fx: " << K.fx << ", fy: " << K.fy << ", cx: " << K.cx << ", cy: " << K.cy
      << ", width: " << K.width << ", height: " << K.height
      << ", refined: " << (config.solver.refine_intrinsics ? "true" : "false") << "}\n";
  out << "distortion: [" << K.distortion[0] << ", " << K.distortion[1] << ", " << K.distortion[2]
      << ", " << K.distortion[3] << ", " << K.distortion[4] << "]\n";
  out << "views:\n";
  for (const ViewResidual& v : r.views)
    out << "  - {name: \"" << v.name << "\", corners: " << v.corners << ", rms_px: " << v.rms_px
        << ", correction_deg: " << v.correction_deg << ", correction_mm: " << v.correction_mm
        << ", correction_sigmas: " << v.correction_sigmas
        << ", outlier: " << (v.outlier ? "true" : "false") << "}\n";
  out << "outlier_views: [";
  for (std::size_t i = 0; i < r.outlier_views.size(); ++i)
    out << (i ? ", " : "") << "\"" << r.outlier_views[i] << "\"";
  out << "]\n";
  return out.str();
}

void write_result(const CalibrationResult& result, const CalibrationConfig& config) {
  try {
    write_file_atomically(config.output, result_yaml(result, config));
  } catch (const FileWriteError& error) {
    throw CalibrationError(error.what());
  }
}

}  // namespace lintel::calibration
