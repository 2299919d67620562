// Degenerate-data checks: every closed-form hand-eye method fails silently on these, so they
// are refused before anything is solved.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "calibration/handeye.hpp"
#include "calibration/robot_poses.hpp"

namespace lintel::calibration {

std::optional<double> rotation_axis_spread_deg(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                               double min_rotation_deg) {
  // Relative motions between every pair of poses; their axes (as lines) must not all be
  // parallel, or the rotation about that axis and the translation along it are unobservable
  // (Tsai & Lenz 1989, Shiu & Ahmad 1989: at least two motions with non-parallel axes).
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  int motions = 0;
  for (std::size_t i = 0; i < T_base_ee.size(); ++i) {
    for (std::size_t j = i + 1; j < T_base_ee.size(); ++j) {
      const Eigen::AngleAxisd motion(T_base_ee[i].linear().transpose() * T_base_ee[j].linear());
      if (std::abs(motion.angle()) * 180.0 / M_PI < min_rotation_deg) continue;
      // Axes in the EE frame of pose i are not comparable across i; use the base frame.
      const Eigen::Vector3d axis = T_base_ee[i].linear() * motion.axis();
      scatter += axis * axis.transpose();
      ++motions;
    }
  }
  if (motions < 2) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  const Eigen::Vector3d l = solver.eigenvalues();  // ascending
  return 2.0 * std::atan(std::sqrt(std::max(0.0, l[1]) / l[2])) * 180.0 / M_PI;
}

void check_input(const CalibrationInput& input, const SolverOptions& options) {
  const std::size_t poses = input.T_base_ee.size();
  if (poses != input.views.size()) {
    std::ostringstream msg;
    msg << "mismatched counts: " << poses << " robot poses but " << input.views.size()
        << " views; give one robot pose per image, in the same order";
    throw CalibrationError(msg.str());
  }
  std::vector<std::string> empty;
  for (const ViewCorners& view : input.views)
    if (view.pixels.size() < 4) empty.push_back(view.name);
  if (!empty.empty()) {
    std::string msg = "views without detections (fewer than 4 board corners): ";
    for (std::size_t i = 0; i < empty.size(); ++i) {
      if (i) msg += ", ";
      msg += empty[i];
    }
    msg += "; remove them and their robot poses, or check the board layout (family, first_id)";
    throw CalibrationError(msg);
  }
  if (poses < 3)
    throw CalibrationError("fewer than 3 poses (" + std::to_string(poses) +
                           "): hand-eye calibration needs at least 3 poses with rotations about "
                           "non-parallel axes; 15-20 are recommended");
  check_robot_units(input.T_base_ee, "robot poses");
  const auto& K = input.intrinsics;
  if (K.fx <= 0 || K.fy <= 0 || K.width <= 0 || K.height <= 0)
    throw CalibrationError("camera intrinsics missing (fx, fy, width, height must be positive)");
  const auto spread = rotation_axis_spread_deg(input.T_base_ee, options.min_rotation_deg);
  if (!spread) {
    std::ostringstream msg;
    msg << "robot rotations too small: fewer than two relative motions rotate by "
        << options.min_rotation_deg << " deg or more; rotate the end effector between poses "
        << "(tilt the camera by 20-40 deg about different axes)";
    throw CalibrationError(msg.str());
  }
  if (*spread < options.min_axis_spread_deg) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "rotation axes nearly parallel: the relative robot rotations' axes spread only "
        << *spread << " deg (needs " << options.min_axis_spread_deg
        << "); the rotation about that axis and the translation along it cannot be recovered. "
        << "Add poses that rotate the end effector about other axes";
    throw CalibrationError(msg.str());
  }
}

}  // namespace lintel::calibration
