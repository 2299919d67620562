// Synthetic hand-eye data for tests and the Monte-Carlo evaluation: board corners projected
// through the pinhole + OpenCV distortion model directly (no rendering), Gaussian pixel noise,
// and robot poses perturbed on the right by per-axis Gaussian rotation/translation noise
// (T_measured = T_true · (Exp(n_r), n_t)). Camera positions on a sphere around the board
// centre (distance, elevation over the board plane, azimuth, roll about the optical axis),
// looking at the centre with a small random aim offset.
#pragma once

#include <cstdint>

#include "calibration/board.hpp"
#include "calibration/types.hpp"

namespace lintel::calibration {

struct SyntheticSetup {
  Mode mode = Mode::kEyeInHand;
  BoardLayout board;            // default: the simulator's 5 x 7 tag36h11 board
  CameraIntrinsics intrinsics;  // default: the simulator's 800 x 600 camera
  Eigen::Isometry3d hand_eye;   // true T_ee_camera (eye in hand) or T_base_camera
  Eigen::Isometry3d target;     // true T_base_board (eye in hand) or T_ee_board
  int poses = 20;
  double min_distance_m = 0.35, max_distance_m = 0.50;
  double min_elevation_deg = 35, max_elevation_deg = 82;
  double azimuth_span_deg = 165, max_roll_deg = 35;
  double pixel_sigma = 0;
  double robot_rotation_sigma_deg = 0, robot_translation_sigma_mm = 0;
  std::uint64_t seed = 1;
};

// The simulator's calibration scenario (sim/scenarios/calibration_tag_board_eye_in_hand.yaml).
SyntheticSetup default_synthetic_setup(Mode mode = Mode::kEyeInHand);

struct SyntheticData {
  CalibrationInput input;  // noisy corners and robot poses
  std::vector<Eigen::Isometry3d> true_T_base_ee;
};

SyntheticData make_synthetic(const SyntheticSetup& setup);

// Pinhole + OpenCV k1 k2 p1 p2 k3 projection of a camera-frame point.
Eigen::Vector2d project(const CameraIntrinsics& K, const Eigen::Vector3d& p_camera);

}  // namespace lintel::calibration
