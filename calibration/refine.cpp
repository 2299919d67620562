// Joint Ceres refinement over all board corners of all views (issue 7): the hand-eye
// transform X, the board's pose Y in its fixed frame, optionally the intrinsics, and one
// correction D_i per robot pose with a Gaussian prior. Robot pose error is real; without D_i
// a pure reprojection refinement trusts the robot exactly and is worse than AX = XB at
// realistic robot noise. Residual chain of one corner p (board frame):
//   eye in hand:  p_cam = X^-1 · (T_i · D_i)^-1 · Y · p     (Y = T_base_board, X = T_ee_camera)
//   eye to hand:  p_cam = X^-1 · (T_i · D_i)    · Y · p     (Y = T_ee_board,  X = T_base_camera)
// X and Y are perturbed on the right around fixed estimates, X = (R0·Exp(dr), t0 + dt), so the
// covariance of (dr, dt) is directly the rotation error in the camera frame and the
// translation error in the parent frame; the estimates are re-centred after every solve.
#include <ceres/ceres.h>
#include <ceres/normal_prior.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>

#include "calibration/handeye.hpp"

namespace lintel::calibration {
namespace {

template <typename T>
void mul(const Eigen::Matrix3d& R, const T* p, T* out) {
  for (int r = 0; r < 3; ++r) out[r] = T(R(r, 0)) * p[0] + T(R(r, 1)) * p[1] + T(R(r, 2)) * p[2];
}

struct CornerResidual {
  Eigen::Matrix3d R_x, R_y, R_robot;
  Eigen::Vector3d t_x, t_y, t_robot, point;
  Eigen::Vector2d pixel;
  double inv_sigma;
  bool eye_in_hand;

  template <typename T>
  bool operator()(const T* x, const T* y, const T* corr, const T* K, T* residual) const {
    const T p[3] = {T(point.x()), T(point.y()), T(point.z())};
    T a[3], b[3];
    // Y · p = R_y Exp(y_r) p + t_y + y_t
    ceres::AngleAxisRotatePoint(y, p, a);
    mul(R_y, a, b);
    for (int k = 0; k < 3; ++k) b[k] += T(t_y[k]) + y[3 + k];
    if (eye_in_hand) {
      // T_i^-1, then D_i^-1 = (Exp(-c_r), -Exp(-c_r) c_t)
      for (int k = 0; k < 3; ++k) b[k] -= T(t_robot[k]);
      mul(Eigen::Matrix3d(R_robot.transpose()), b, a);
      for (int k = 0; k < 3; ++k) a[k] -= corr[3 + k];
      const T minus_r[3] = {-corr[0], -corr[1], -corr[2]};
      ceres::AngleAxisRotatePoint(minus_r, a, b);
    } else {
      // D_i = (Exp(c_r), c_t), then T_i
      ceres::AngleAxisRotatePoint(corr, b, a);
      for (int k = 0; k < 3; ++k) a[k] += corr[3 + k];
      mul(R_robot, a, b);
      for (int k = 0; k < 3; ++k) b[k] += T(t_robot[k]);
    }
    // X^-1 · q = Exp(-x_r) R_x^T (q - t_x - x_t)
    for (int k = 0; k < 3; ++k) b[k] -= T(t_x[k]) + x[3 + k];
    mul(Eigen::Matrix3d(R_x.transpose()), b, a);
    const T minus_x[3] = {-x[0], -x[1], -x[2]};
    T c[3];
    ceres::AngleAxisRotatePoint(minus_x, a, c);
    if (c[2] <= T(1e-6)) return false;
    const T u = c[0] / c[2], v = c[1] / c[2];
    const T r2 = u * u + v * v;
    const T radial = T(1) + K[4] * r2 + K[5] * r2 * r2 + K[8] * r2 * r2 * r2;
    const T ud = u * radial + T(2) * K[6] * u * v + K[7] * (r2 + T(2) * u * u);
    const T vd = v * radial + K[6] * (r2 + T(2) * v * v) + T(2) * K[7] * u * v;
    residual[0] = (K[0] * ud + K[2] - T(pixel.x())) * T(inv_sigma);
    residual[1] = (K[1] * vd + K[3] - T(pixel.y())) * T(inv_sigma);
    return true;
  }
};

// The same residual with the intrinsics held: autodiff then carries 18 derivatives, not 27.
struct CornerResidualFixedK {
  CornerResidual corner;
  std::array<double, 9> K;
  template <typename T>
  bool operator()(const T* x, const T* y, const T* corr, T* residual) const {
    T k[9];
    for (int i = 0; i < 9; ++i) k[i] = T(K[i]);
    return corner(x, y, corr, k, residual);
  }
};

Eigen::Isometry3d apply(const Eigen::Isometry3d& base, const double* delta) {
  Eigen::Isometry3d out = base;
  const Eigen::Vector3d r(delta[0], delta[1], delta[2]);
  if (r.norm() > 0)
    out.linear() = base.linear() * Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
  out.translation() = base.translation() + Eigen::Vector3d(delta[3], delta[4], delta[5]);
  return out;
}

struct State {
  Eigen::Isometry3d X, Y;
  std::array<double, 9> K;
  std::vector<std::array<double, 6>> corrections;
};

struct Problem {
  std::unique_ptr<ceres::Problem> problem;
  std::array<double, 6> x{}, y{};
  std::vector<std::unique_ptr<CornerResidual>> residuals;
};

// Builds the problem around `state` with pixel weights 1/sigma; solves; re-centres X and Y.
ceres::Solver::Summary solve(const CalibrationInput& input, const SolverOptions& options,
                             State& state, double pixel_sigma, Problem& out) {
  out.problem = std::make_unique<ceres::Problem>();
  out.x.fill(0);
  out.y.fill(0);
  out.residuals.clear();
  ceres::Problem& problem = *out.problem;
  const bool eye_in_hand = input.mode == Mode::kEyeInHand;
  const double loss_scale = options.loss_scale_px / pixel_sigma;
  for (std::size_t i = 0; i < input.views.size(); ++i) {
    const ViewCorners& view = input.views[i];
    for (std::size_t j = 0; j < view.pixels.size(); ++j) {
      auto* functor = new CornerResidual{state.X.linear(),
                                         state.Y.linear(),
                                         input.T_base_ee[i].linear(),
                                         state.X.translation(),
                                         state.Y.translation(),
                                         input.T_base_ee[i].translation(),
                                         view.board_points[j],
                                         view.pixels[j],
                                         1.0 / pixel_sigma,
                                         eye_in_hand};
      out.residuals.emplace_back(functor);
      ceres::LossFunction* loss = nullptr;
      if (options.loss == RobustLoss::kHuber) loss = new ceres::HuberLoss(loss_scale);
      if (options.loss == RobustLoss::kCauchy) loss = new ceres::CauchyLoss(loss_scale);
      if (options.refine_intrinsics) {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerResidual, 2, 6, 6, 6, 9>(
                                     functor, ceres::DO_NOT_TAKE_OWNERSHIP),
                                 loss, out.x.data(), out.y.data(), state.corrections[i].data(),
                                 state.K.data());
      } else {
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CornerResidualFixedK, 2, 6, 6, 6>(
                                     new CornerResidualFixedK{*functor, state.K}),
                                 loss, out.x.data(), out.y.data(), state.corrections[i].data());
      }
    }
  }
  const double sr = options.robot_rotation_sigma_deg * M_PI / 180.0;
  const double st = options.robot_translation_sigma_mm / 1000.0;
  std::vector<int> held;
  for (int k = 0; k < 3; ++k) {
    if (sr <= 0) held.push_back(k);
    if (st <= 0) held.push_back(3 + k);
  }
  ceres::Matrix A = ceres::Matrix::Zero(6, 6);
  for (int k = 0; k < 3; ++k) {
    A(k, k) = sr > 0 ? 1.0 / sr : 0.0;
    A(3 + k, 3 + k) = st > 0 ? 1.0 / st : 0.0;
  }
  for (auto& correction : state.corrections) {
    if (held.size() == 6) {
      correction.fill(0);
      problem.SetParameterBlockConstant(correction.data());
      continue;
    }
    problem.AddResidualBlock(new ceres::NormalPrior(A, ceres::Vector::Zero(6)), nullptr,
                             correction.data());
    if (!held.empty()) {
      for (int k : held) correction[k] = 0;
      problem.SetManifold(correction.data(), new ceres::SubsetManifold(6, held));
    }
  }

  ceres::Solver::Options solver_options;
  // The robot corrections are independent given X and Y: Schur-eliminate them (a 12 x 12
  // reduced system instead of the dense normal equations of all blocks).
  const bool corrections_free = held.size() < 6;
  solver_options.linear_solver_type = corrections_free ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  if (corrections_free) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (auto& correction : state.corrections) ordering->AddElementToGroup(correction.data(), 0);
    ordering->AddElementToGroup(out.x.data(), 1);
    ordering->AddElementToGroup(out.y.data(), 1);
    if (options.refine_intrinsics) ordering->AddElementToGroup(state.K.data(), 1);
    solver_options.linear_solver_ordering = ordering;
  }
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = 1e-10;
  solver_options.parameter_tolerance = 1e-10;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return summary;
}

// Pixel residual (u, v) of one corner at the current parameters.
Eigen::Vector2d pixel_residual(const CornerResidual& r, const Problem& p, const State& s,
                               std::size_t view) {
  double res[2];
  if (!r(p.x.data(), p.y.data(), s.corrections[view].data(), s.K.data(), res)) return {1e6, 1e6};
  return Eigen::Vector2d(res[0], res[1]) / r.inv_sigma;
}

}  // namespace

CalibrationResult refine(const CalibrationInput& input, const SolverOptions& options,
                         const RefineStart& start) {
  const CameraIntrinsics& K = input.intrinsics;
  State state{start.hand_eye,
              start.target,
              {K.fx, K.fy, K.cx, K.cy, K.distortion[0], K.distortion[1], K.distortion[2],
               K.distortion[3], K.distortion[4]},
              std::vector<std::array<double, 6>>(input.views.size(), std::array<double, 6>{})};
  std::size_t observations = 0;
  for (const ViewCorners& view : input.views) observations += view.pixels.size();
  const double free_params = 12.0 + (options.refine_intrinsics ? 9.0 : 0.0);
  const double dof = std::max(1.0, 2.0 * static_cast<double>(observations) - free_params);

  Problem problem;
  double sigma = options.pixel_sigma > 0 ? options.pixel_sigma : 0.5;
  const int passes = options.pixel_sigma > 0 ? 1 : 2;
  int iterations = 0;
  for (int pass = 0; pass < passes; ++pass) {
    const ceres::Solver::Summary summary = solve(input, options, state, sigma, problem);
    iterations += static_cast<int>(summary.iterations.size());
    if (summary.termination_type == ceres::FAILURE)
      throw CalibrationError("Ceres refinement failed: " + summary.message);
    if (options.pixel_sigma <= 0) {
      double squared = 0;
      std::size_t index = 0;
      for (std::size_t i = 0; i < input.views.size(); ++i)
        for (std::size_t j = 0; j < input.views[i].pixels.size(); ++j, ++index)
          squared += pixel_residual(*problem.residuals[index], problem, state, i).squaredNorm();
      sigma = std::max(1e-3, std::sqrt(squared / dof));
    }
    if (pass + 1 < passes) {
      state.X = apply(state.X, problem.x.data());
      state.Y = apply(state.Y, problem.y.data());
    }
  }

  CalibrationResult result;
  result.mode = input.mode;
  result.transform = apply(state.X, problem.x.data());
  result.target = apply(state.Y, problem.y.data());
  result.pixel_sigma = sigma;
  result.iterations = iterations;
  result.intrinsics = K;
  result.intrinsics.fx = state.K[0];
  result.intrinsics.fy = state.K[1];
  result.intrinsics.cx = state.K[2];
  result.intrinsics.cy = state.K[3];
  for (int k = 0; k < 5; ++k) result.intrinsics.distortion[k] = state.K[4 + k];

  // Per-view RMS (root mean squared 2D residual) and outlier views.
  std::size_t index = 0;
  double total = 0;
  for (std::size_t i = 0; i < input.views.size(); ++i) {
    double squared = 0;
    for (std::size_t j = 0; j < input.views[i].pixels.size(); ++j, ++index)
      squared += pixel_residual(*problem.residuals[index], problem, state, i).squaredNorm();
    total += squared;
    const int n = static_cast<int>(input.views[i].pixels.size());
    const auto& c = state.corrections[i];
    const double rot = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    const double trans = std::sqrt(c[3] * c[3] + c[4] * c[4] + c[5] * c[5]);
    const double sr = options.robot_rotation_sigma_deg * M_PI / 180.0;
    const double st = options.robot_translation_sigma_mm / 1000.0;
    const double mahalanobis = std::sqrt((sr > 0 ? rot * rot / (sr * sr) : 0.0) +
                                         (st > 0 ? trans * trans / (st * st) : 0.0));
    result.views.push_back({input.views[i].name, n, std::sqrt(squared / n), false,
                            rot * 180.0 / M_PI, trans * 1000.0, mahalanobis});
  }
  result.rms_px = std::sqrt(total / static_cast<double>(observations));
  std::vector<double> rms;
  for (const ViewResidual& view : result.views) rms.push_back(view.rms_px);
  std::nth_element(rms.begin(), rms.begin() + static_cast<long>(rms.size() / 2), rms.end());
  const double median = rms[rms.size() / 2];
  std::vector<double> sigmas;
  for (const ViewResidual& view : result.views) sigmas.push_back(view.correction_sigmas);
  std::nth_element(sigmas.begin(), sigmas.begin() + static_cast<long>(sigmas.size() / 2),
                   sigmas.end());
  const double correction_limit = std::max(options.outlier_correction_sigmas,
                                           options.outlier_view_factor * sigmas[sigmas.size() / 2]);
  for (ViewResidual& view : result.views) {
    view.outlier = (view.rms_px > options.outlier_view_factor * median && view.rms_px > 1.0) ||
                   view.correction_sigmas > correction_limit;
    if (view.outlier) result.outlier_views.push_back(view.name);
  }
  double rot2 = 0, trans2 = 0;
  for (const auto& c : state.corrections) {
    rot2 += c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    trans2 += c[3] * c[3] + c[4] * c[4] + c[5] * c[5];
  }
  const double n = static_cast<double>(state.corrections.size());
  result.robot_correction_rms_deg = std::sqrt(rot2 / n) * 180.0 / M_PI;
  result.robot_correction_rms_mm = std::sqrt(trans2 / n) * 1000.0;

  if (options.compute_covariance) {
    ceres::Covariance::Options cov_options;
    const std::vector<std::pair<const double*, const double*>> blocks = {
        {problem.x.data(), problem.x.data()}};
    // Sparse QR is fast; dense SVD copes with a rank-deficient Jacobian when that fails.
    cov_options.algorithm_type = ceres::SPARSE_QR;
    auto covariance = std::make_unique<ceres::Covariance>(cov_options);
    bool computed = covariance->Compute(blocks, problem.problem.get());
    if (!computed) {
      cov_options.algorithm_type = ceres::DENSE_SVD;
      cov_options.null_space_rank = -1;
      covariance = std::make_unique<ceres::Covariance>(cov_options);
      computed = covariance->Compute(blocks, problem.problem.get());
    }
    if (computed) {
      ceres::Covariance& cov = *covariance;
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
      cov.GetCovarianceBlock(problem.x.data(), problem.x.data(), C.data());
      result.covariance = C;
      result.covariance_ok = C.allFinite();
      result.sigma_rotation_deg = std::sqrt(C.block<3, 3>(0, 0).trace()) * 180.0 / M_PI;
      result.sigma_translation_mm = std::sqrt(C.block<3, 3>(3, 3).trace()) * 1000.0;
    }
  }
  return result;
}

}  // namespace lintel::calibration
