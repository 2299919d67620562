// Converters: the sensor pose they write (default, levelled by the world's up direction, given)
// and `convert depth` with colour images.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/convert.hpp"
#include "nodes/io/dataset.hpp"
#include "tests/groundtruth/convert_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

// An optical frame looking along world x and pitched down by pitch_deg (world z up).
Eigen::Matrix3d pitched_camera(double pitch_deg) {
  return (Eigen::AngleAxisd(pitch_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string pose_row(int frame, const Eigen::Vector3d& t, const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  std::string row = std::to_string(frame) + "," + std::to_string(0.1 * frame);
  for (double v : {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()}) {
    char text[32];
    std::snprintf(text, sizeof text, ",%.17g", v);
    row += text;
  }
  return row + "\n";
}

// Two frames of a camera pitched 30 deg down; between them it rises 1 m straight up.
struct PitchedRecording {
  TempDir dir;
  fs::path depth_dir, poses, yaml;
  PitchedRecording() {
    depth_dir = dir.path() / "depth";
    fs::create_directories(depth_dir);
    for (int i = 0; i < 2; ++i)
      cv::imwrite((depth_dir / (std::to_string(i) + ".png")).string(),
                  cv::Mat(4, 6, CV_16UC1, cv::Scalar(2000)));
    const Eigen::Matrix3d R = pitched_camera(30);
    poses = dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n" + pose_row(0, {3, 4, 1.5}, R) +
                                       pose_row(1, {3, 4, 2.5}, R));
    yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2.5\ncy: 1.5\n");
  }
  io::Dataset convert(const std::string& name, const groundtruth::SensorPoseOptions& pose,
                      groundtruth::ConversionReport* report = nullptr) {
    const fs::path out = dir.path() / name;
    const auto result =
        groundtruth::convert_depth_folder(depth_input(depth_dir, yaml, poses), out.string(), pose);
    if (report) *report = result;
    return io::read_dataset(out);
  }
};

// The documented default: the base looks along the first frame's viewing direction, pitch
// included, so "up" in the recording is not the dataset world's z.
TEST(ConvertPose, DefaultSensorPoseTiltsTheWorldByTheFirstFramesPitch) {
  PitchedRecording recording;
  groundtruth::ConversionReport report;
  const io::Dataset dataset = recording.convert("default", {}, &report);
  const Eigen::Vector3d rise = dataset.frames[1].T_world_base->translation();
  EXPECT_NEAR(rise.z(), std::cos(30 * M_PI / 180), 1e-9);   // 1 m up shows as 0.87 m up
  EXPECT_NEAR(rise.x(), -std::sin(30 * M_PI / 180), 1e-9);  // and 0.5 m backwards
  EXPECT_NE(report.sensor_pose.find("tilted by the first frame's pitch"), std::string::npos)
      << report.sensor_pose;
}

TEST(ConvertPose, WorldUpLevelsTheSensorPose) {
  PitchedRecording recording;
  groundtruth::SensorPoseOptions pose;
  pose.world_up = std::array<double, 3>{0, 0, 2};  // any length
  pose.sensor_height_m = 1.2;
  groundtruth::ConversionReport report;
  const io::Dataset dataset = recording.convert("levelled", pose, &report);
  EXPECT_TRUE(dataset.frames[0].T_world_base->isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  const Eigen::Vector3d rise = dataset.frames[1].T_world_base->translation();
  EXPECT_NEAR(rise.x(), 0, 1e-9);
  EXPECT_NEAR(rise.y(), 0, 1e-9);
  EXPECT_NEAR(rise.z(), 1, 1e-9);
  const Eigen::Isometry3d T_base_depth = dataset.find_sensor("depth")->T_base_sensor;
  EXPECT_NEAR(T_base_depth.translation().z(), 1.2, 1e-12);
  // The camera looks 30 deg below the base's x axis, level sideways.
  const Eigen::Vector3d view = T_base_depth.linear().col(2);
  EXPECT_NEAR(view.z(), -std::sin(30 * M_PI / 180), 1e-9);
  EXPECT_NEAR(view.y(), 0, 1e-9);
  EXPECT_NEAR(T_base_depth.linear().col(0).z(), 0, 1e-9);  // image rows level
  EXPECT_NE(report.sensor_pose.find("30 deg down"), std::string::npos) << report.sensor_pose;
}

TEST(ConvertPose, GivenSensorPoseWins) {
  PitchedRecording recording;
  groundtruth::SensorPoseOptions pose;
  pose.world_up = std::array<double, 3>{0, 0, 1};
  pose.sensor_pose = std::array<double, 6>{0.1, 0, 1.0, -90, 0, -90};
  const io::Dataset dataset = recording.convert("given", pose);
  const Eigen::Isometry3d T_base_depth = dataset.find_sensor("depth")->T_base_sensor;
  EXPECT_NEAR(T_base_depth.translation().x(), 0.1, 1e-12);
  EXPECT_NEAR(T_base_depth.linear().col(2).x(), 1.0, 1e-12);  // looks along base x
}

TEST(ConvertDepthColor, PairsByStemAndCountsTheUnpaired) {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  fs::create_directories(dir.path() / "color");
  for (int i = 0; i < 3; ++i)
    cv::imwrite((dir.path() / "depth" / (std::to_string(i) + ".png")).string(),
                cv::Mat(4, 6, CV_16UC1, cv::Scalar(1000 + i)));
  for (const char* stem : {"0000", "0002", "0005"})  // integer stems pair as numbers
    cv::imwrite((dir.path() / "color" / (std::string(stem) + ".jpg")).string(),
                cv::Mat(4, 6, CV_8UC3, cv::Scalar(10, 20, 30)));
  const auto poses = dir.write("poses.csv",
                               "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n1,1,0,0,0,0,0,0,1\n"
                               "2,2,0,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2.5\ncy: 1.5\ndepth_scale: 0.0005\n");
  const fs::path out = dir.path() / "dataset";
  const auto report = groundtruth::convert_depth_folder(
      depth_input(dir.path() / "depth", yaml, poses, (dir.path() / "color")), out.string());
  EXPECT_EQ(report.written, 2);
  ASSERT_EQ(report.unassociated.size(), 2u);  // depth 1 and colour 5
  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 2u);
  EXPECT_EQ(dataset.frames[1].frame, 2);
  EXPECT_EQ(dataset.frames[1].file("color"), "color/000002.jpg");
  EXPECT_EQ(dataset.frames[1].file("depth"), "depth/000002.png");
  ASSERT_NE(dataset.find_sensor("color"), nullptr);
  EXPECT_EQ(dataset.find_sensor("color")->intrinsics->width, 6);
  EXPECT_DOUBLE_EQ(*dataset.find_sensor("depth")->depth_scale, 0.0005);
  EXPECT_FALSE(dataset.find_sensor("color")->depth_scale.has_value());
}

TEST(ConvertDepthColor, PairsByNameOrderWhenNoStemMatches) {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  fs::create_directories(dir.path() / "color");
  for (const char* stem : {"depth_a", "depth_b"})
    cv::imwrite((dir.path() / "depth" / (std::string(stem) + ".png")).string(),
                cv::Mat(4, 6, CV_16UC1, cv::Scalar(1000)));
  cv::imwrite((dir.path() / "color" / "rgb_1.png").string(),
              cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 1, 1)));
  cv::imwrite((dir.path() / "color" / "rgb_2.png").string(),
              cv::Mat(4, 6, CV_8UC3, cv::Scalar(2, 2, 2)));
  const auto poses =
      dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n1,1,0,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2.5\ncy: 1.5\n");
  const fs::path out = dir.path() / "dataset";
  const auto report = groundtruth::convert_depth_folder(
      depth_input(dir.path() / "depth", yaml, poses, (dir.path() / "color")), out.string());
  EXPECT_EQ(report.written, 2);
  EXPECT_TRUE(report.unassociated.empty());
  const cv::Mat second = cv::imread((out / "color" / "000001.png").string());
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(second.at<cv::Vec3b>(0, 0)[0], 2);  // rgb_2 went with depth_b
}

}  // namespace
}  // namespace lintel::testing
