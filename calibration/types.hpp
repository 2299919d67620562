// Hand-eye (camera-arm) calibration: the data types shared by the board layout, detection,
// degenerate-data checks, closed-form initial estimates and the Ceres refinement.
// Units: metres and radians inside; degrees and millimetres only in reports (`*_deg`, `*_mm`).
// Pixels use OpenCV's convention (the centre of the top-left pixel is (0, 0)).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lintel::calibration {

// Every refusal of the input (degenerate data, unit mistakes, bad files) is one of these, with
// a message that says what was wrong and what to do.
class CalibrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  std::array<double, 5> distortion{};  // OpenCV k1 k2 p1 p2 k3
};

// The board corners seen in one view: pixels[i] is the image of board_points[i] (board frame).
struct ViewCorners {
  std::string name;  // image file or "view N"
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> board_points;
};

// eye_in_hand: camera on the end effector, board fixed in the base frame; solves T_ee_camera.
// eye_to_hand: camera fixed in the base frame, board on the end effector; solves T_base_camera.
enum class Mode { kEyeInHand, kEyeToHand };
enum class HandEyeMethod { kTsai, kPark, kHoraud, kAndreff, kDaniilidis };
enum class RobustLoss { kNone, kHuber, kCauchy };

struct CalibrationInput {
  Mode mode = Mode::kEyeInHand;
  CameraIntrinsics intrinsics;
  std::vector<Eigen::Isometry3d> T_base_ee;  // one per view, from forward kinematics
  std::vector<ViewCorners> views;
};

struct SolverOptions {
  // Closed-form start (cv::calibrateHandEye); `best_initial` tries all five methods and keeps
  // the one with the lowest reprojection RMS.
  HandEyeMethod initial_method = HandEyeMethod::kPark;
  bool best_initial = true;
  bool refine_intrinsics = false;
  // Per-pose robot corrections with a Gaussian prior (per axis, in the end-effector frame);
  // a sigma of 0 holds the robot poses fixed (pure reprojection refinement).
  double robot_rotation_sigma_deg = 0.05;
  double robot_translation_sigma_mm = 0.5;
  // Pixel noise sigma; 0 estimates it from the residuals (two passes).
  double pixel_sigma = 0;
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale_px = 2.0;
  // A view is an outlier when its RMS residual exceeds this factor times the median view RMS
  // (and 1 px); with drop_outlier_views it is removed and the calibration rerun once.
  double outlier_view_factor = 3.0;
  // ... or when its robot correction is more than max(this, outlier_view_factor x the median
  // view's) prior sigmas (Mahalanobis, 6 dof) away:
  // a gross robot-pose error is absorbed by the correction instead of the residuals.
  double outlier_correction_sigmas = 5.0;
  bool drop_outlier_views = false;
  bool compute_covariance = true;
  int max_iterations = 100;
  // Refusals: relative-rotation axes spread less than this (deg), rotations smaller than this.
  double min_axis_spread_deg = 5.0;
  double min_rotation_deg = 2.0;
};

struct ViewResidual {
  std::string name;
  int corners = 0;
  double rms_px = 0;
  bool outlier = false;
  double correction_deg = 0, correction_mm = 0;  // the robot pose correction of this view
  double correction_sigmas = 0;                  // its Mahalanobis norm under the prior
};

struct CalibrationResult {
  Mode mode = Mode::kEyeInHand;
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();  // T_ee_camera or T_base_camera
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();     // T_base_board or T_ee_board
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();    // the closed-form estimate
  HandEyeMethod initial_method = HandEyeMethod::kPark;
  // Covariance of (rotation perturbation in the camera frame [rad], translation [m]):
  // transform = T0 * (Exp(dr), dt) with dt in the parent frame (EE or base).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  bool covariance_ok = false;
  double sigma_rotation_deg = 0;    // sqrt(trace) of the rotation block: RMS angle error
  double sigma_translation_mm = 0;  // sqrt(trace) of the translation block: RMS distance error
  CameraIntrinsics intrinsics;
  std::vector<ViewResidual> views;
  std::vector<std::string> outlier_views;
  double rms_px = 0;
  double pixel_sigma = 0;  // used for weighting (given or estimated)
  double robot_correction_rms_deg = 0, robot_correction_rms_mm = 0;
  int iterations = 0;
};

using Progress = std::function<void(const std::string& stage)>;

std::string to_string(Mode mode);
std::string to_string(HandEyeMethod method);
Mode parse_mode(const std::string& text);
HandEyeMethod parse_method(const std::string& text);
RobustLoss parse_loss(const std::string& text);
inline constexpr std::array<HandEyeMethod, 5> kAllMethods = {
    HandEyeMethod::kTsai, HandEyeMethod::kPark, HandEyeMethod::kHoraud, HandEyeMethod::kAndreff,
    HandEyeMethod::kDaniilidis};

// Rotation angle (deg) and translation distance (mm) between two transforms.
double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translation_error_mm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

}  // namespace lintel::calibration
