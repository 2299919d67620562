// The solver on synthetic data: exact data gives the exact answer; noisy data lands within
// the tolerance the Monte-Carlo evaluation justifies (docs/accuracy.md, suite calibration);
// eye to hand; the covariance is sane (symmetric, positive, consistent with the errors).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"

namespace lc = lintel::calibration;

namespace {

lc::SolverOptions exact_options() {
  lc::SolverOptions options;
  options.robot_rotation_sigma_deg = 0.05;
  options.robot_translation_sigma_mm = 0.5;
  return options;
}

}  // namespace

TEST(CalibrationSolver, ExactDataGivesExactAnswerEyeInHand) {
  const lc::SyntheticSetup setup = lc::default_synthetic_setup();
  const lc::SyntheticData data = lc::make_synthetic(setup);
  const lc::CalibrationResult result = lc::calibrate(data.input, exact_options());
  EXPECT_LT(lc::rotation_error_deg(result.transform, setup.hand_eye), 1e-5);
  EXPECT_LT(lc::translation_error_mm(result.transform, setup.hand_eye), 1e-4);
  EXPECT_LT(lc::translation_error_mm(result.target, setup.target), 1e-4);
  EXPECT_LT(result.rms_px, 1e-5);
  EXPECT_TRUE(result.outlier_views.empty());
}

TEST(CalibrationSolver, ExactDataEveryInitialMethodConverges) {
  const lc::SyntheticSetup setup = lc::default_synthetic_setup();
  const lc::SyntheticData data = lc::make_synthetic(setup);
  for (lc::HandEyeMethod method : lc::kAllMethods) {
    lc::SolverOptions options = exact_options();
    options.best_initial = false;
    options.initial_method = method;
    const lc::CalibrationResult result = lc::calibrate(data.input, options);
    EXPECT_EQ(result.initial_method, method);
    EXPECT_LT(lc::translation_error_mm(result.transform, setup.hand_eye), 1e-4)
        << lc::to_string(method);
  }
}

TEST(CalibrationSolver, ExactDataGivesExactAnswerEyeToHand) {
  const lc::SyntheticSetup setup = lc::default_synthetic_setup(lc::Mode::kEyeToHand);
  const lc::SyntheticData data = lc::make_synthetic(setup);
  const lc::CalibrationResult result = lc::calibrate(data.input, exact_options());
  EXPECT_LT(lc::rotation_error_deg(result.transform, setup.hand_eye), 1e-5);
  EXPECT_LT(lc::translation_error_mm(result.transform, setup.hand_eye), 1e-4);
  EXPECT_LT(lc::translation_error_mm(result.target, setup.target), 1e-4);
}

TEST(CalibrationSolver, RefinesIntrinsicsFromAWrongStart) {
  const lc::SyntheticSetup setup = lc::default_synthetic_setup();
  lc::SyntheticData data = lc::make_synthetic(setup);
  data.input.intrinsics.fx *= 1.01;
  data.input.intrinsics.cy += 3;
  lc::SolverOptions options = exact_options();
  options.refine_intrinsics = true;
  const lc::CalibrationResult result = lc::calibrate(data.input, options);
  EXPECT_NEAR(result.intrinsics.fx, setup.intrinsics.fx, 1e-3);
  EXPECT_NEAR(result.intrinsics.cy, setup.intrinsics.cy, 1e-3);
  EXPECT_LT(lc::translation_error_mm(result.transform, setup.hand_eye), 1e-3);
}

// Tolerances: the Monte-Carlo RMS error at 20 poses, 1 px, 0.1 deg / 1 mm is 1.16 mm and 0.10 deg
// and the reported 1-sigma matches it (docs/accuracy.md, suite calibration); 4 sigma bounds a
// single run, and the fixed seeds make the test deterministic.
TEST(CalibrationSolver, NoisyDataWithinMonteCarloTolerance) {
  for (lc::Mode mode : {lc::Mode::kEyeInHand, lc::Mode::kEyeToHand}) {
    for (std::uint64_t seed : {1, 2, 3}) {
      lc::SyntheticSetup setup = lc::default_synthetic_setup(mode);
      setup.seed = seed;
      setup.pixel_sigma = 1.0;
      setup.robot_rotation_sigma_deg = 0.1;
      setup.robot_translation_sigma_mm = 1.0;
      const lc::SyntheticData data = lc::make_synthetic(setup);
      lc::SolverOptions options;
      options.robot_rotation_sigma_deg = 0.1;
      options.robot_translation_sigma_mm = 1.0;
      const lc::CalibrationResult result = lc::calibrate(data.input, options);
      const double rot = lc::rotation_error_deg(result.transform, setup.hand_eye);
      const double trans = lc::translation_error_mm(result.transform, setup.hand_eye);
      SCOPED_TRACE(lc::to_string(mode) + " seed " + std::to_string(seed));
      EXPECT_LT(rot, 4 * result.sigma_rotation_deg + 0.02);
      EXPECT_LT(trans, 4 * result.sigma_translation_mm + 0.2);
      EXPECT_LT(trans, 4.0);
      EXPECT_NEAR(result.pixel_sigma, 1.0, 0.1);
    }
  }
}

TEST(CalibrationSolver, CovarianceIsSaneAndShrinksWithMoreViews) {
  double previous = 1e9;
  for (int poses : {10, 40}) {
    lc::SyntheticSetup setup = lc::default_synthetic_setup();
    setup.poses = poses;
    setup.pixel_sigma = 0.5;
    setup.robot_rotation_sigma_deg = 0.05;
    setup.robot_translation_sigma_mm = 0.5;
    const lc::CalibrationResult result =
        lc::calibrate(lc::make_synthetic(setup).input, exact_options());
    ASSERT_TRUE(result.covariance_ok);
    EXPECT_LT((result.covariance - result.covariance.transpose()).norm(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(result.covariance);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    EXPECT_GT(result.sigma_translation_mm, 0.01);
    EXPECT_LT(result.sigma_translation_mm, 5.0);
    EXPECT_LT(result.sigma_translation_mm, previous);
    previous = result.sigma_translation_mm;
  }
}

TEST(CalibrationSolver, FlagsAndDropsAnOutlierView) {
  lc::SyntheticSetup setup = lc::default_synthetic_setup();
  setup.pixel_sigma = 0.3;
  lc::SyntheticData data = lc::make_synthetic(setup);
  // A robot pose recorded for the wrong image: 3 cm and 2 deg off.
  Eigen::Isometry3d& bad = data.input.T_base_ee[7];
  bad.translation() += Eigen::Vector3d(0.03, 0, 0);
  bad.linear() =
      bad.linear() * Eigen::AngleAxisd(0.035, Eigen::Vector3d::UnitX()).toRotationMatrix();
  lc::SolverOptions options = exact_options();
  const lc::CalibrationResult flagged = lc::calibrate(data.input, options);
  ASSERT_EQ(flagged.outlier_views.size(), 1u);
  EXPECT_EQ(flagged.outlier_views[0], "view 7");
  options.drop_outlier_views = true;
  const lc::CalibrationResult dropped = lc::calibrate(data.input, options);
  EXPECT_LT(lc::translation_error_mm(dropped.transform, setup.hand_eye), 0.5);
  EXPECT_EQ(dropped.views.size(), 20u);
}
