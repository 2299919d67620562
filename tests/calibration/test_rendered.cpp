// End to end on rendered simulator images: lintel_sim renders the 20 views of
// sim/scenarios/calibration_tag_board_eye_in_hand.yaml, libapriltag detects the board, the
// solver calibrates, and the result is compared with groundtruth.json `arm` (the true
// T_ee_camera). The simulated robot reports exact poses, so the error is the detection's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "calibration/config.hpp"
#include "calibration/handeye.hpp"
#include "calibration/synthetic.hpp"
#include "sim/simulate.hpp"
#include "tests/helpers.hpp"

namespace lc = lintel::calibration;

namespace {

const std::string kScenario =
    std::string(LINTEL_SOURCE_DIR) + "/sim/scenarios/calibration_tag_board_eye_in_hand.yaml";

// One rendered dataset for the whole test program.
const std::filesystem::path& dataset() {
  static lintel::testing::TempDir dir;
  static const std::filesystem::path path = [] {
    const auto out = dir.path() / "calib";
    lintel::sim::simulate(kScenario, out.string(), lintel::sim::SimOptions{});
    return out;
  }();
  return path;
}

Eigen::Isometry3d pose_of(const nlohmann::json& j) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const auto& q = j.at("quat_xyzw");
  pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(j.at("xyz")[0], j.at("xyz")[1], j.at("xyz")[2]);
  return pose;
}

nlohmann::json groundtruth() {
  std::ifstream in(dataset() / "groundtruth.json");
  return nlohmann::json::parse(in);
}

lc::CalibrationConfig config() {
  lintel::testing::TempDir dir;
  const auto path =
      dir.write("calib.yaml",
                "board: {family: tag36h11, rows: 5, cols: 7, tag_size: 0.04, "
                "spacing: 0.012, first_id: 0}\ndataset: " +
                    dataset().string() + "\noutput: " + (dataset() / "r.yaml").string() + "\n");
  return lc::load_config(path.string());
}

}  // namespace

// Detected corners against the true corners projected into each view (checks the 0.5 px
// convention shift and the corner order).
TEST(CalibrationRendered, DetectedCornersMatchProjectedTruth) {
  const nlohmann::json gt = groundtruth();
  const lc::CalibrationConfig cfg = config();
  const lc::CalibrationInput input = lc::load_input(cfg);
  ASSERT_EQ(input.views.size(), 20u);
  const Eigen::Isometry3d X = pose_of(gt["arm"]["sensors"]["color"]["T_ee_sensor"]);
  // Board origin in the world = tag 0's first corner (the base is the world: static trajectory).
  const auto& c0 = gt["tags"][0]["corners"][0];
  Eigen::Isometry3d T_base_board = Eigen::Isometry3d::Identity();
  T_base_board.translation() = Eigen::Vector3d(c0[0], c0[1], c0[2]);
  double squared = 0, worst = 0;
  std::size_t count = 0, tags = 0;
  for (std::size_t i = 0; i < input.views.size(); ++i) {
    const Eigen::Isometry3d T_camera_board = (input.T_base_ee[i] * X).inverse() * T_base_board;
    for (std::size_t k = 0; k < input.views[i].pixels.size(); ++k) {
      const Eigen::Vector2d truth =
          lc::project(input.intrinsics, T_camera_board * input.views[i].board_points[k]);
      const double e = (truth - input.views[i].pixels[k]).norm();
      squared += e * e;
      worst = std::max(worst, e);
      ++count;
    }
    tags += input.views[i].pixels.size() / 4;
  }
  const double rms = std::sqrt(squared / static_cast<double>(count));
  RecordProperty("corner_rms_px", std::to_string(rms));
  EXPECT_GT(tags, 20u * 30u);  // most of the 35 tags in every view
  EXPECT_LT(rms, 0.3);
  EXPECT_LT(worst, 1.5);
}

TEST(CalibrationRendered, CalibrationRecoversTheTrueHandEye) {
  const nlohmann::json gt = groundtruth();
  const Eigen::Isometry3d truth = pose_of(gt["arm"]["sensors"]["color"]["T_ee_sensor"]);
  const lc::CalibrationConfig cfg = config();
  const lc::CalibrationInput input = lc::load_input(cfg);
  lc::SolverOptions options = cfg.solver;
  const lc::CalibrationResult result = lc::calibrate(input, options);
  const double rot = lc::rotation_error_deg(result.transform, truth);
  const double trans = lc::translation_error_mm(result.transform, truth);
  RecordProperty("rotation_error_deg", std::to_string(rot));
  RecordProperty("translation_error_mm", std::to_string(trans));
  std::cout << "rendered: rotation error " << rot << " deg, translation error " << trans
            << " mm, RMS " << result.rms_px << " px, 1-sigma " << result.sigma_rotation_deg
            << " deg / " << result.sigma_translation_mm << " mm, initial ("
            << lc::to_string(result.initial_method) << ") "
            << lc::rotation_error_deg(result.initial, truth) << " deg / "
            << lc::translation_error_mm(result.initial, truth) << " mm\n";
  EXPECT_LT(rot, 0.1);
  EXPECT_LT(trans, 1.0);
  EXPECT_TRUE(result.outlier_views.empty());
}
