// `lintel calibrate CONFIG`: hand-eye (camera-arm) calibration from AprilTag board views and
// robot poses (docs/calibration.md), one progress line per stage on stderr; and
// `lintel calibrate --monte-carlo`: the solver against OpenCV's methods on synthetic data
// (docs/accuracy.md, suite calibration).
#include <chrono>
#include <fstream>
#include <iostream>

#include "apps/lintel/commands.hpp"
#include "calibration/config.hpp"
#include "calibration/handeye.hpp"
#include "calibration/monte_carlo.hpp"

namespace lintel::cli {

namespace {

int monte_carlo(const CalibrateArgs& args) {
  calibration::MonteCarloOptions options;
  options.trials = args.trials;
  options.seed = args.seed;
  options.progress = [](const std::string& line) {
    std::cerr << "lintel calibrate: " << line << "\n";
  };
  const auto rows = calibration::run_monte_carlo(options);
  const std::string markdown = calibration::monte_carlo_markdown(rows, options);
  if (args.output.empty()) {
    std::cout << markdown;
    return kExitOk;
  }
  std::ofstream out(args.output);
  out << markdown;
  if (!out.flush()) {
    std::cerr << "lintel calibrate: error: cannot write " << args.output << "\n";
    return kExitProcessing;
  }
  std::cerr << "lintel calibrate: tables written to " << args.output << "\n";
  return kExitOk;
}

}  // namespace

int calibrate(const CalibrateArgs& args) {
  try {
    if (args.monte_carlo) return monte_carlo(args);
    if (args.config.empty()) {
      std::cerr
          << "lintel calibrate: error: give a CONFIG file (docs/calibration.md) or --monte-carlo\n";
      return kExitConfig;
    }
    const auto start = std::chrono::steady_clock::now();
    auto progress = [&](const std::string& stage) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "lintel calibrate: [" << std::fixed;
      std::cerr.precision(2);
      std::cerr << seconds << " s] " << stage << "\n";
      std::cerr.unsetf(std::ios::floatfield);
    };
    calibration::CalibrationConfig config = calibration::load_config(args.config);
    if (!args.output.empty()) config.output = args.output;
    progress("config " + args.config + ": " + calibration::to_string(config.mode));
    const calibration::CalibrationInput input = calibration::load_input(config, progress);
    const calibration::CalibrationResult result =
        calibration::calibrate(input, config.solver, progress);
    calibration::write_result(result, config);
    progress("written " + config.output);
    const Eigen::Vector3d t = result.transform.translation();
    const Eigen::Quaterniond q(result.transform.linear());
    std::cout.precision(6);
    std::cout << "lintel calibrate: "
              << (config.mode == calibration::Mode::kEyeInHand ? "T_ee_camera" : "T_base_camera")
              << " xyz [" << t.x() << ", " << t.y() << ", " << t.z() << "] m, quat_xyzw [" << q.x()
              << ", " << q.y() << ", " << q.z() << ", " << q.w() << "], 1-sigma "
              << result.sigma_rotation_deg << " deg / " << result.sigma_translation_mm
              << " mm, RMS " << result.rms_px << " px, " << result.outlier_views.size()
              << " outlier views\n";
    return kExitOk;
  } catch (const calibration::CalibrationError& e) {
    std::cerr << "lintel calibrate: error: " << e.what() << "\n";
    return kExitConfig;
  }
}

}  // namespace lintel::cli
