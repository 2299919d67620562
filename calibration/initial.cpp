// Closed-form starting point: per-view board poses by solvePnP, then cv::calibrateHandEye
// (Tsai-Lenz, Park-Martin, Horaud-Dornaika, Andreff, Daniilidis), then the board's pose in its
// fixed frame averaged over the views.
#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "calibration/handeye.hpp"

namespace lintel::calibration {
namespace {

cv::Mat camera_matrix(const CameraIntrinsics& K) {
  return (cv::Mat_<double>(3, 3) << K.fx, 0, K.cx, 0, K.fy, K.cy, 0, 0, 1);
}

void split(const Eigen::Isometry3d& pose, std::vector<cv::Mat>& R, std::vector<cv::Mat>& t) {
  cv::Mat r, tt;
  const Eigen::Matrix3d linear = pose.linear();
  const Eigen::Vector3d translation = pose.translation();
  cv::eigen2cv(linear, r);
  cv::eigen2cv(translation, tt);
  R.push_back(r);
  t.push_back(tt);
}

cv::HandEyeCalibrationMethod to_cv(HandEyeMethod method) {
  switch (method) {
    case HandEyeMethod::kTsai:
      return cv::CALIB_HAND_EYE_TSAI;
    case HandEyeMethod::kPark:
      return cv::CALIB_HAND_EYE_PARK;
    case HandEyeMethod::kHoraud:
      return cv::CALIB_HAND_EYE_HORAUD;
    case HandEyeMethod::kAndreff:
      return cv::CALIB_HAND_EYE_ANDREFF;
    case HandEyeMethod::kDaniilidis:
      return cv::CALIB_HAND_EYE_DANIILIDIS;
  }
  return cv::CALIB_HAND_EYE_TSAI;
}

}  // namespace

std::vector<Eigen::Isometry3d> board_poses_in_camera(const CalibrationInput& input) {
  const cv::Mat K = camera_matrix(input.intrinsics);
  const cv::Mat dist(1, 5, CV_64F, const_cast<double*>(input.intrinsics.distortion.data()));
  std::vector<Eigen::Isometry3d> poses;
  for (const ViewCorners& view : input.views) {
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    for (std::size_t i = 0; i < view.pixels.size(); ++i) {
      object.emplace_back(view.board_points[i].x(), view.board_points[i].y(),
                          view.board_points[i].z());
      image.emplace_back(view.pixels[i].x(), view.pixels[i].y());
    }
    cv::Mat rvec, tvec;
    // IPPE gives the planar pose in closed form; the iterative refinement polishes it.
    bool ok = cv::solvePnP(object, image, K, dist, rvec, tvec, false, cv::SOLVEPNP_IPPE);
    if (ok) ok = cv::solvePnP(object, image, K, dist, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
    if (!ok) throw CalibrationError("board pose failed in view " + view.name);
    cv::Mat R;
    cv::Rodrigues(rvec, R);
    Eigen::Matrix3d linear;
    Eigen::Vector3d translation;
    cv::cv2eigen(R, linear);
    cv::cv2eigen(tvec, translation);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = linear;
    pose.translation() = translation;
    poses.push_back(pose);
  }
  return poses;
}

Eigen::Isometry3d opencv_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                  const std::vector<Eigen::Isometry3d>& T_camera_board, Mode mode,
                                  HandEyeMethod method) {
  std::vector<cv::Mat> R_gripper, t_gripper, R_target, t_target;
  for (std::size_t i = 0; i < T_base_ee.size(); ++i) {
    // Eye to hand: OpenCV's recipe is to pass base->gripper (the inverse) and read the result
    // as T_base_camera.
    split(mode == Mode::kEyeInHand ? T_base_ee[i] : T_base_ee[i].inverse(), R_gripper, t_gripper);
    split(T_camera_board[i], R_target, t_target);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(R_gripper, t_gripper, R_target, t_target, R, t, to_cv(method));
  Eigen::Matrix3d linear;
  Eigen::Vector3d translation;
  cv::cv2eigen(R, linear);
  cv::cv2eigen(t, translation);
  // Re-orthonormalise (Andreff's linear solution is only approximately a rotation).
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(linear, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d rotation = svd.matrixU() * svd.matrixV().transpose();
  if (rotation.determinant() < 0) {
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1;
    rotation = U * svd.matrixV().transpose();
  }
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() = rotation;
  result.translation() = translation;
  if (!result.matrix().allFinite())
    throw CalibrationError("calibrateHandEye (" + to_string(method) + ") failed");
  return result;
}

Eigen::Isometry3d target_from_hand_eye(const std::vector<Eigen::Isometry3d>& T_base_ee,
                                       const std::vector<Eigen::Isometry3d>& T_camera_board,
                                       Mode mode, const Eigen::Isometry3d& hand_eye) {
  Eigen::Matrix4d quaternions = Eigen::Matrix4d::Zero();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < T_base_ee.size(); ++i) {
    const Eigen::Isometry3d target = mode == Mode::kEyeInHand
                                         ? T_base_ee[i] * hand_eye * T_camera_board[i]
                                         : T_base_ee[i].inverse() * hand_eye * T_camera_board[i];
    const Eigen::Quaterniond q(target.linear());
    const Eigen::Vector4d v = q.coeffs();
    quaternions += v * v.transpose();
    translation += target.translation();
  }
  // Markley's quaternion mean: the principal eigenvector of sum q q^T.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(quaternions);
  const Eigen::Vector4d mean = solver.eigenvectors().col(3);
  Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
  result.linear() =
      Eigen::Quaterniond(mean[3], mean[0], mean[1], mean[2]).normalized().toRotationMatrix();
  result.translation() = translation / static_cast<double>(T_base_ee.size());
  return result;
}

}  // namespace lintel::calibration
