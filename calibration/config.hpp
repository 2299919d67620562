// The `lintel calibrate CONFIG` file: what to read (board layout, images / dataset /
// precomputed corners, robot poses, intrinsics), the mode and solver options, and where to
// write the result. Relative paths are relative to the config file's folder. Unknown keys
// are errors. Format: docs/calibration.md.
#pragma once

#include <string>
#include <vector>

#include "calibration/board.hpp"
#include "calibration/detect.hpp"
#include "calibration/types.hpp"

namespace lintel::calibration {

struct CalibrationConfig {
  BoardLayout board;
  std::string dataset;  // dataset folder (sensor.yaml, CAMERA/ images, robot_poses.csv)
  std::string camera = "color";
  std::string images;   // folder of images, sorted by name
  std::string corners;  // precomputed corners YAML instead of images
  std::string robot_poses;
  bool has_intrinsics = false;
  CameraIntrinsics intrinsics;
  Mode mode = Mode::kEyeInHand;
  std::string output;
  DetectorParams detector;
  SolverOptions solver;
};

CalibrationConfig load_config(const std::string& path);

// Intrinsics of sensor `camera` from a dataset's sensor.yaml.
CameraIntrinsics load_dataset_intrinsics(const std::string& dataset, const std::string& camera);

// Precomputed corners: `views: [{name, corners: [{id, pixels: [[u, v] x 4]}]}]` (OpenCV pixels).
std::vector<ViewCorners> load_corners_yaml(const std::string& path, const BoardLayout& board);

// Sorted image files (png, jpg, jpeg, bmp, tif) of a folder.
std::vector<std::string> list_images(const std::string& folder);

// Everything the solver needs, read as the config says; progress lines through `progress`.
CalibrationInput load_input(const CalibrationConfig& config, const Progress& progress = {});

// The result YAML (docs/calibration.md), written to a temporary file and renamed.
std::string result_yaml(const CalibrationResult& result, const CalibrationConfig& config);
void write_result(const CalibrationResult& result, const CalibrationConfig& config);

}  // namespace lintel::calibration
