// Monte-Carlo evaluation of the hand-eye solver against OpenCV's five calibrateHandEye
// methods on synthetic eye-in-hand data (synthetic.hpp: corners projected through the
// pinhole + distortion model directly, no rendering): board 0.35-0.50 m away, 10/20/40 poses,
// pixel noise 0.3 / 1 px, robot noise 0.05 deg / 0.5 mm and 0.1 deg / 1 mm per axis.
// `lintel calibrate --monte-carlo` prints the tables of docs/accuracy.md (suite calibration).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace lintel::calibration {

struct MonteCarloRow {
  int poses = 0;
  double pixel_sigma = 0, robot_rotation_deg = 0, robot_translation_mm = 0;
  int trials = 0;
  // RMS over trials of the error magnitude.
  double ours_rotation_deg = 0, ours_translation_mm = 0;
  // RMS over trials of the reported 1-sigma (sqrt of the covariance block's trace).
  double sigma_rotation_deg = 0, sigma_translation_mm = 0;
  std::array<double, 5> opencv_rotation_deg{}, opencv_translation_mm{};  // kAllMethods order
};

struct MonteCarloOptions {
  int trials = 50;
  std::uint64_t seed = 1;
  std::function<void(const std::string&)> progress;
};

std::vector<MonteCarloRow> run_monte_carlo(const MonteCarloOptions& options);

// The tables (Markdown) with the command that produced them.
std::string monte_carlo_markdown(const std::vector<MonteCarloRow>& rows,
                                 const MonteCarloOptions& options);

}  // namespace lintel::calibration
