// Hand-eye calibration: degenerate-data checks, closed-form initial estimates with OpenCV's
// calibrateHandEye, and the joint Ceres refinement (refine.cpp).
#pragma once

#include <optional>

#include "calibration/types.hpp"

namespace lintel::calibration {

// Refuses data no method can calibrate from, with a message saying what to do: fewer than 3
// poses, mismatched counts, views without detections, translations that look like
// millimetres, relative-rotation axes nearly parallel or rotations too small.
void check_input(const CalibrationInput& input, const SolverOptions& options);

// Spread (deg) of the rotation axes of all relative robot motions with an angle above
// min_rotation_deg: 2 atan(sqrt(l2 / l1)) of the axes' scatter matrix (0 when parallel).
// Returns nothing when fewer than two such motions exist.
std::optional<double> rotation_axis_spread_deg(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                               double min_rotation_deg);

// Board pose in the camera frame per view (solvePnP on the corners, undistorting with the
// intrinsics).
std::vector<Eigen::Isometry3d> board_poses_in_camera(const CalibrationInput& input);

// cv::calibrateHandEye with one method: T_ee_camera (eye in hand) or T_base_camera (eye to hand).
Eigen::Isometry3d opencv_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                  const std::vector<Eigen::Isometry3d>& T_camera_board, Mode mode,
                                  HandEyeMethod method);

// The board's pose in its fixed frame (base for eye in hand, EE for eye to hand) given the
// hand-eye transform: the rotation-averaged mean over the views.
Eigen::Isometry3d target_from_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                       const std::vector<Eigen::Isometry3d>& T_camera_board,
                                       Mode mode, const Eigen::Isometry3d& hand_eye);

// Checks, initial estimate, Ceres refinement, covariance, per-view residuals and outliers.
CalibrationResult calibrate(const CalibrationInput& input, const SolverOptions& options,
                            const Progress& progress = {});

// The Ceres stage alone, from a given start (used by calibrate and the Monte-Carlo tool).
struct RefineStart {
  Eigen::Isometry3d hand_eye;
  Eigen::Isometry3d target;
};
CalibrationResult refine(const CalibrationInput& input, const SolverOptions& options,
                         const RefineStart& start);

}  // namespace lintel::calibration
