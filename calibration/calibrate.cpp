// calibrate(): checks -> board poses (PnP) -> closed-form start -> Ceres refinement.
#include <cmath>
#include <sstream>

#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"

namespace lintel::calibration {
namespace {

// Reprojection RMS of a start (no robot corrections), to choose among the OpenCV methods.
double start_rms(const CalibrationInput& input, const RefineStart& start) {
  double squared = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < input.views.size(); ++i) {
    const Eigen::Isometry3d T_camera_board =
        input.mode == Mode::kEyeInHand
            ? (input.T_base_ee[i] * start.hand_eye).inverse() * start.target
            : start.hand_eye.inverse() * input.T_base_ee[i] * start.target;
    for (std::size_t k = 0; k < input.views[i].pixels.size(); ++k) {
      const Eigen::Vector3d p = T_camera_board * input.views[i].board_points[k];
      if (p.z() <= 1e-6) return INFINITY;
      squared += (project(input.intrinsics, p) - input.views[i].pixels[k]).squaredNorm();
      ++count;
    }
  }
  return std::sqrt(squared / static_cast<double>(count));
}

}  // namespace

CalibrationResult calibrate(const CalibrationInput& input, const SolverOptions& options,
                            const Progress& progress) {
  auto stage = [&](const std::string& text) {
    if (progress) progress(text);
  };
  check_input(input, options);
  std::size_t corners = 0;
  for (const ViewCorners& view : input.views) corners += view.pixels.size();
  {
    std::ostringstream msg;
    msg << "checked " << input.views.size() << " views, " << corners << " corners";
    stage(msg.str());
  }
  const std::vector<Eigen::Isometry3d> board = board_poses_in_camera(input);
  stage("board poses by PnP in " + std::to_string(board.size()) + " views");

  RefineStart start{};
  HandEyeMethod chosen = options.initial_method;
  if (options.best_initial) {
    double best = INFINITY;
    for (HandEyeMethod method : kAllMethods) {
      try {
        const Eigen::Isometry3d X = opencv_hand_eye(input.T_base_ee, board, input.mode, method);
        const RefineStart candidate{X, target_from_hand_eye(input.T_base_ee, board, input.mode, X)};
        const double rms = start_rms(input, candidate);
        if (rms < best) {
          best = rms;
          start = candidate;
          chosen = method;
        }
      } catch (const CalibrationError&) {
        // a method that fails is simply not chosen
      }
    }
    if (!std::isfinite(best)) throw CalibrationError("every calibrateHandEye method failed");
  } else {
    start.hand_eye = opencv_hand_eye(input.T_base_ee, board, input.mode, chosen);
    start.target = target_from_hand_eye(input.T_base_ee, board, input.mode, start.hand_eye);
  }
  stage("initial estimate: " + to_string(chosen));

  CalibrationResult result = refine(input, options, start);
  result.initial = start.hand_eye;
  result.initial_method = chosen;
  {
    std::ostringstream msg;
    msg.precision(3);
    msg << "refined: " << result.iterations << " iterations, RMS " << result.rms_px
        << " px, 1-sigma " << result.sigma_rotation_deg << " deg / " << result.sigma_translation_mm
        << " mm, " << result.outlier_views.size() << " outlier views";
    stage(msg.str());
  }
  if (options.drop_outlier_views && !result.outlier_views.empty()) {
    CalibrationInput kept = input;
    kept.views.clear();
    kept.T_base_ee.clear();
    for (std::size_t i = 0; i < input.views.size(); ++i) {
      if (result.views[i].outlier) continue;
      kept.views.push_back(input.views[i]);
      kept.T_base_ee.push_back(input.T_base_ee[i]);
    }
    SolverOptions again = options;
    again.drop_outlier_views = false;
    stage("dropping " + std::to_string(result.outlier_views.size()) + " outlier views");
    CalibrationResult rerun = calibrate(kept, again, progress);
    rerun.outlier_views = result.outlier_views;
    for (const ViewResidual& view : result.views)
      if (view.outlier) rerun.views.push_back(view);
    return rerun;
  }
  return result;
}

}  // namespace lintel::calibration
