// Degenerate data is refused with an error that names the problem.
#include <gtest/gtest.h>

#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"

namespace lc = lintel::calibration;

namespace {

std::string error_of(const lc::CalibrationInput& input) {
  try {
    lc::calibrate(input, lc::SolverOptions{});
  } catch (const lc::CalibrationError& e) {
    return e.what();
  }
  return "";
}

lc::SyntheticData data(int poses = 20) {
  lc::SyntheticSetup setup = lc::default_synthetic_setup();
  setup.poses = poses;
  return lc::make_synthetic(setup);
}

}  // namespace

TEST(CalibrationDegenerate, FewerThanThreePoses) {
  EXPECT_NE(error_of(data(2).input).find("fewer than 3 poses"), std::string::npos);
}

TEST(CalibrationDegenerate, MismatchedCounts) {
  lc::SyntheticData d = data();
  d.input.T_base_ee.pop_back();
  EXPECT_NE(error_of(d.input).find("mismatched counts: 19 robot poses but 20 views"),
            std::string::npos);
}

TEST(CalibrationDegenerate, ViewsWithoutDetections) {
  lc::SyntheticData d = data();
  d.input.views[4].pixels.clear();
  d.input.views[4].board_points.clear();
  const std::string error = error_of(d.input);
  EXPECT_NE(error.find("views without detections"), std::string::npos);
  EXPECT_NE(error.find("view 4"), std::string::npos);
}

TEST(CalibrationDegenerate, TranslationsInMillimetres) {
  lc::SyntheticData d = data();
  for (auto& pose : d.input.T_base_ee) pose.translation() *= 1000.0;
  EXPECT_NE(error_of(d.input).find("look like millimetres"), std::string::npos);
}

TEST(CalibrationDegenerate, RotationAxesNearlyParallel) {
  // The robot only turns about one base axis (a pan-only wrist): every relative rotation has
  // the same axis.
  lc::SyntheticData d = data(10);
  const Eigen::Isometry3d first = d.input.T_base_ee[0];
  for (std::size_t i = 0; i < d.input.T_base_ee.size(); ++i) {
    Eigen::Isometry3d pose = first;
    pose.linear() = Eigen::AngleAxisd(0.1 * static_cast<double>(i), Eigen::Vector3d::UnitZ())
                        .toRotationMatrix() *
                    first.linear();
    pose.translation() +=
        Eigen::Vector3d(0.01 * static_cast<double>(i), 0.02 * std::sin(static_cast<double>(i)), 0);
    d.input.T_base_ee[i] = pose;
  }
  const auto spread = lc::rotation_axis_spread_deg(d.input.T_base_ee, 2.0);
  ASSERT_TRUE(spread.has_value());
  EXPECT_LT(*spread, 0.1);
  EXPECT_NE(error_of(d.input).find("rotation axes nearly parallel"), std::string::npos);
}

TEST(CalibrationDegenerate, PureTranslations) {
  lc::SyntheticData d = data(6);
  for (auto& pose : d.input.T_base_ee) pose.linear() = d.input.T_base_ee[0].linear();
  EXPECT_NE(error_of(d.input).find("robot rotations too small"), std::string::npos);
}

TEST(CalibrationDegenerate, WellSpreadPosesPass) {
  const lc::SyntheticData d = data();
  const auto spread = lc::rotation_axis_spread_deg(d.input.T_base_ee, 2.0);
  ASSERT_TRUE(spread.has_value());
  EXPECT_GT(*spread, 30.0);
  EXPECT_EQ(error_of(d.input), "");
}
