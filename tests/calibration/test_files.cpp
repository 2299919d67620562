// Board layouts, robot pose files, the config file and the result YAML.
#include <gtest/gtest.h>

#include <filesystem>

#include "calibration/config.hpp"
#include "calibration/handeye.hpp"
#include "calibration/robot_poses.hpp"
#include "calibration/synthetic.hpp"
#include "tests/helpers.hpp"

namespace lc = lintel::calibration;
using lintel::testing::TempDir;

namespace {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const lc::CalibrationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CalibrationFiles, BoardCornersFollowTheSimulatorLayout) {
  const lc::BoardLayout board = lc::parse_board_yaml(
      "{family: tag36h11, rows: 5, cols: 7, tag_size: 0.04, spacing: 0.012, first_id: 0}", "t");
  // Tag 8 is row 1, column 1; corners bottom-left, bottom-right, top-right, top-left.
  const auto corners = *board.tag_corners(8);
  EXPECT_TRUE(corners[0].isApprox(Eigen::Vector3d(0.052, 0.052, 0)));
  EXPECT_TRUE(corners[2].isApprox(Eigen::Vector3d(0.092, 0.092, 0)));
  EXPECT_FALSE(board.tag_corners(35).has_value());
  EXPECT_TRUE(board.center().isApprox(Eigen::Vector3d(0.176, 0.124, 0)));
}

TEST(CalibrationFiles, BoardErrors) {
  EXPECT_NE(error_of([] {
              lc::parse_board_yaml("{rows: 5, cols: 7, tag_size: 40}", "b.yaml");
            }).find("looks like millimetres"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              lc::parse_board_yaml("{rows: 5, cols: 7, tag_size: 0.04, tagsize: 1}", "b.yaml");
            }).find("unknown key 'tagsize'"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              lc::parse_board_yaml("{rows: 5, tag_size: 0.04}", "b.yaml");
            }).find("missing key 'cols'"),
            std::string::npos);
}

TEST(CalibrationFiles, RobotPosesCsvAndYamlAgree) {
  TempDir dir;
  const auto csv = dir.write("poses.csv",
                             "frame,x,y,z,qx,qy,qz,qw\n0,0.5,0.2,1.0,0,0,0.7071068,0.7071068\n"
                             "1,0.4,0.1,1.1,1,0,0,0\n");
  const auto yaml = dir.write("poses.yaml",
                              "poses:\n  - {xyz: [0.5, 0.2, 1.0], rpy_deg: [0, 0, 90]}\n"
                              "  - {xyz: [0.4, 0.1, 1.1], quat_xyzw: [1, 0, 0, 0]}\n");
  const auto a = lc::load_robot_poses(csv.string());
  const auto b = lc::load_robot_poses(yaml.string());
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(a[i].isApprox(b[i], 1e-6));
}

TEST(CalibrationFiles, RobotPosesInMillimetresAreRefused) {
  TempDir dir;
  const auto csv = dir.write("poses.csv", "frame,x,y,z,qx,qy,qz,qw\n0,500,200,1000,0,0,0,1\n");
  EXPECT_NE(error_of([&] { lc::load_robot_poses(csv.string()); }).find("look like millimetres"),
            std::string::npos);
  const auto bad = dir.write("bad.csv", "frame,x,y,z,qx,qy,qz,qw\n0,0.5,0.2,1.0,0,0,0.5,0.5\n");
  EXPECT_NE(error_of([&] { lc::load_robot_poses(bad.string()); }).find("not 1"), std::string::npos);
}

TEST(CalibrationFiles, ConfigErrors) {
  TempDir dir;
  const auto unknown =
      dir.write("a.yaml", "board: {rows: 5, cols: 7, tag_size: 0.04}\noutput: r.yaml\nimagez: x\n");
  EXPECT_NE(error_of([&] { lc::load_config(unknown.string()); }).find("unknown key 'imagez'"),
            std::string::npos);
  const auto no_source =
      dir.write("b.yaml", "board: {rows: 5, cols: 7, tag_size: 0.04}\noutput: r.yaml\n");
  EXPECT_NE(error_of([&] { lc::load_config(no_source.string()); }).find("give one of"),
            std::string::npos);
  const auto no_k = dir.write("c.yaml",
                              "board: {rows: 5, cols: 7, tag_size: 0.04}\noutput: r.yaml\n"
                              "corners: c.yaml\nrobot_poses: p.csv\n");
  EXPECT_NE(error_of([&] { lc::load_config(no_k.string()); }).find("intrinsics"),
            std::string::npos);
}

TEST(CalibrationFiles, PrecomputedCornersThroughTheConfigAndResultYaml) {
  TempDir dir;
  const lc::SyntheticSetup setup = lc::default_synthetic_setup();
  const lc::SyntheticData data = lc::make_synthetic(setup);
  // Write corners and poses files from the synthetic data.
  std::string corners = "views:\n", poses = "frame,x,y,z,qx,qy,qz,qw\n";
  for (std::size_t i = 0; i < data.input.views.size(); ++i) {
    const auto& view = data.input.views[i];
    corners += "  - name: v" + std::to_string(i) + "\n    corners:\n";
    for (std::size_t k = 0; k < view.pixels.size(); k += 4) {
      const Eigen::Vector3d p = view.board_points[k];
      const int id = static_cast<int>(std::lround(p.y() / 0.052)) * 7 +
                     static_cast<int>(std::lround(p.x() / 0.052));
      corners += "      - {id: " + std::to_string(id) + ", pixels: [";
      for (int c = 0; c < 4; ++c) {
        char text[64];
        std::snprintf(text, sizeof text, "%s[%.9f, %.9f]", c ? ", " : "", view.pixels[k + c].x(),
                      view.pixels[k + c].y());
        corners += text;
      }
      corners += "]}\n";
    }
    const Eigen::Isometry3d& T = data.input.T_base_ee[i];
    const Eigen::Quaterniond q(T.linear());
    char line[256];
    std::snprintf(line, sizeof line, "%zu,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f,%.12f\n", i,
                  T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                  q.z(), q.w());
    poses += line;
  }
  dir.write("corners.yaml", corners);
  dir.write("poses.csv", poses);
  const auto config_path = dir.write(
      "calib.yaml",
      "board: {rows: 5, cols: 7, tag_size: 0.04, spacing: 0.012}\ncorners: "
      "corners.yaml\nrobot_poses: poses.csv\n"
      "intrinsics: {fx: 600, fy: 600, cx: 399.5, cy: 299.5, width: 800, height: 600,\n"
      "             distortion: [-0.05, 0.01, 0.0005, -0.0003, 0]}\n"
      "mode: eye_in_hand\noutput: out/result.yaml\nsolver: {initial_method: tsai, loss: cauchy}\n");
  const lc::CalibrationConfig config = lc::load_config(config_path.string());
  const lc::CalibrationInput input = lc::load_input(config);
  const lc::CalibrationResult result = lc::calibrate(input, config.solver);
  EXPECT_LT(lc::translation_error_mm(result.transform, setup.hand_eye), 1e-3);
  lc::write_result(result, config);
  const std::string text = lintel::testing::read_text(dir.path() / "out/result.yaml");
  EXPECT_NE(text.find("T_ee_camera:"), std::string::npos);
  EXPECT_NE(text.find("quat_xyzw:"), std::string::npos);
  EXPECT_NE(text.find("rpy_deg: [1.5000, -2.0000, 90.0000]"), std::string::npos) << text;
  EXPECT_NE(text.find("covariance:"), std::string::npos);
  EXPECT_NE(text.find("initial_method: tsai"), std::string::npos);
  EXPECT_NE(text.find("{name: \"v19\""), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out/result.yaml.partial"));
}
