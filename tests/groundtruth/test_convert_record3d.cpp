// `lintel convert record3d`: a Record3D "EXR + JPG" export with known ARKit poses. A world point
// seen by two frames from different poses must back-project through the converted dataset
// (depth PNG, depth intrinsics, odometry, T_base_sensor) to one point, at the height gravity
// gives it; and malformed metadata.json names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/convert.hpp"
#include "nodes/io/dataset.hpp"
#include "tests/groundtruth/convert_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kColorWidth = 64, kColorHeight = 48, kDepthWidth = 16, kDepthHeight = 12;
constexpr double kFx = 60, kCx = 31.5, kCy = 23.5;  // colour camera
// The depth camera as the converter must derive it (scale 1/4, pixel centres kept).
constexpr double kDepthFx = kFx / 4, kDepthCx = (kCx + 0.5) / 4 - 0.5,
                 kDepthCy = (kCy + 0.5) / 4 - 0.5;

// One frame of the fixture: an ARKit camera-to-world rotation (x right, y up, z back), and
// the depth pixel and optical depth at which it sees the world point.
struct View {
  double yaw_deg, pitch_deg;  // about ARKit's y (up), then the camera's x (positive: looks up)
  int u, v;
  double depth_m;
};

const Eigen::Vector3d kWorldPoint(0.3, 1.1, -2.0);  // ARKit world: 1.1 m above its origin

Eigen::Matrix3d arkit_rotation(const View& view) {
  return (Eigen::AngleAxisd(view.yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(view.pitch_deg * M_PI / 180, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The camera position that puts kWorldPoint at (u, v) and depth_m in this view.
Eigen::Vector3d arkit_position(const View& view) {
  const double z = view.depth_m;
  const Eigen::Vector3d optical((view.u - kDepthCx) / kDepthFx * z,
                                (view.v - kDepthCy) / kDepthFx * z, z);
  const Eigen::Vector3d arkit_camera(optical.x(), -optical.y(), -optical.z());
  return kWorldPoint - arkit_rotation(view) * arkit_camera;
}

nlohmann::json pose_json(const View& view) {
  const Eigen::Quaterniond q(arkit_rotation(view));
  const Eigen::Vector3d t = arkit_position(view);
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

// Frame 0 looks 20 deg down, frame 1 from elsewhere 5 deg up; frame 2 has no valid depth and
// colour 3 no depth image. Depths are off the millimetre grid so the conversion rounds them.
const std::vector<View> kViews = {
    {10, -20, 5, 8, 2.3456}, {-35, 5, 12, 3, 1.7891}, {0, 0, 0, 0, 0}};

nlohmann::json metadata() {
  nlohmann::json poses = nlohmann::json::array();
  for (const View& view : kViews) poses.push_back(pose_json(view));
  return {{"K", {kFx, 0, 0, 0, kFx, 0, kCx, kCy, 1}},
          {"w", kColorWidth},
          {"h", kColorHeight},
          {"dw", kDepthWidth},
          {"dh", kDepthHeight},
          {"fps", 60},
          {"poses", poses},
          {"initPose", poses[0]}};
}

fs::path write_export(const TempDir& dir, const nlohmann::json& meta) {
  const fs::path root = dir.path() / "EXR_RGBD";
  fs::create_directories(root / "depth");
  fs::create_directories(root / "rgb");
  for (std::size_t i = 0; i < kViews.size(); ++i) {
    cv::Mat metres(kDepthHeight, kDepthWidth, CV_32FC1,
                   cv::Scalar(i == 2 ? std::nanf("") : static_cast<float>(kViews[i].depth_m)));
    metres.at<float>(0, kDepthWidth - 1) = std::nanf("");  // a pixel without a return
    write_one_channel_exr(root / "depth" / (std::to_string(i) + ".exr"), metres, "R");
  }
  for (int i = 0; i < 4; ++i)
    cv::imwrite((root / "rgb" / (std::to_string(i) + ".jpg")).string(),
                cv::Mat(kColorHeight, kColorWidth, CV_8UC3, cv::Scalar(40, 80, 120)));
  std::ofstream(root / "metadata.json") << meta.dump(1);
  return root;
}

// Pixel (u, v) of a frame back-projected into the dataset's world.
Eigen::Vector3d back_project(const io::Dataset& dataset, const io::DatasetFrame& frame, int u,
                             int v) {
  const io::SensorInfo& depth = *dataset.find_sensor("depth");
  const cv::Mat units =
      cv::imread((dataset.root / frame.file("depth")).string(), cv::IMREAD_UNCHANGED);
  const double z = units.at<std::uint16_t>(v, u) * *depth.depth_scale;
  const io::CameraIntrinsics& k = *depth.intrinsics;
  const Eigen::Vector3d optical((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
  return *frame.T_world_base * depth.T_base_sensor * optical;
}

TEST(ConvertRecord3d, AWorldPointSeenTwiceBackProjectsToOnePointAtItsHeight) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot read EXR";
  const fs::path root = write_export(dir, metadata());
  const fs::path out = dir.path() / "dataset";
  const auto report = groundtruth::convert_record3d(root.string(), out.string());
  EXPECT_EQ(report.written, 2);
  ASSERT_EQ(report.dropped.size(), 1u);
  EXPECT_NE(report.dropped[0].find("2.exr"), std::string::npos);
  ASSERT_EQ(report.unassociated.size(), 1u);
  EXPECT_NE(report.unassociated[0].find("3.jpg"), std::string::npos);
  EXPECT_NE(report.sensor_pose.find("levelled"), std::string::npos) << report.sensor_pose;

  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 2u);
  EXPECT_DOUBLE_EQ(dataset.frames[1].t, 1.0 / 60);
  EXPECT_EQ(dataset.frames[1].file("color"), "color/000001.jpg");
  const io::SensorInfo& depth = *dataset.find_sensor("depth");
  const io::SensorInfo& color = *dataset.find_sensor("color");
  EXPECT_DOUBLE_EQ(color.intrinsics->fx, kFx);
  EXPECT_EQ(color.intrinsics->width, kColorWidth);
  EXPECT_DOUBLE_EQ(depth.intrinsics->fx, kDepthFx);
  EXPECT_DOUBLE_EQ(depth.intrinsics->cx, kDepthCx);
  EXPECT_DOUBLE_EQ(depth.intrinsics->cy, kDepthCy);
  EXPECT_EQ(depth.intrinsics->height, kDepthHeight);
  EXPECT_TRUE(color.T_base_sensor.isApprox(depth.T_base_sensor, 1e-12));
  // Levelled by gravity: the first camera looks 20 deg below the base's x axis.
  EXPECT_NEAR(depth.T_base_sensor.linear().col(2).z(), -std::sin(20 * M_PI / 180), 1e-9);
  EXPECT_TRUE(dataset.frames[0].T_world_base->isApprox(Eigen::Isometry3d::Identity(), 1e-12));

  // Error budget: each depth is rounded to 1 mm, moving its point along the pixel's ray by at
  // most 0.5 mm x |(x/z, y/z, 1)| (1.03 and 1.06 for the two pixels), so the two points are
  // at most 1.05 mm apart; poses and intrinsics are exact to ~1e-12.
  constexpr double kToleranceM = 1.1e-3;
  const Eigen::Vector3d seen0 = back_project(dataset, dataset.frames[0], kViews[0].u, kViews[0].v);
  const Eigen::Vector3d seen1 = back_project(dataset, dataset.frames[1], kViews[1].u, kViews[1].v);
  EXPECT_LT((seen0 - seen1).norm(), kToleranceM)
      << seen0.transpose() << " vs " << seen1.transpose();
  // The world is the levelled base under the first camera (sensor height 0): z is the point's
  // height above that camera along ARKit's up (y), the horizontal distance is kept.
  const Eigen::Vector3d offset = kWorldPoint - arkit_position(kViews[0]);
  EXPECT_NEAR(seen0.z(), offset.y(), kToleranceM);
  EXPECT_NEAR(seen0.head<2>().norm(), std::hypot(offset.x(), offset.z()), kToleranceM);
  // Without levelling (the sensor pose given as the plain default) the height is wrong by
  // far more than the tolerance: the check above can fail.
  groundtruth::SensorPoseOptions unlevelled;
  unlevelled.sensor_pose = std::array<double, 6>{0, 0, 0, -90, 0, -90};
  groundtruth::convert_record3d(root.string(), (dir.path() / "tilted").string(), unlevelled);
  const io::Dataset tilted = io::read_dataset(dir.path() / "tilted");
  EXPECT_GT(
      std::abs(back_project(tilted, tilted.frames[0], kViews[0].u, kViews[0].v).z() - offset.y()),
      0.5);
}

// The ConvertError converting `root` gives, or "(no error)"; nothing may be left behind.
std::string conversion_error(const TempDir& dir, const fs::path& root) {
  try {
    groundtruth::convert_record3d(root.string(), (dir.path() / "out").string());
  } catch (const groundtruth::ConvertError& e) {
    EXPECT_FALSE(fs::exists(dir.path() / "out"));
    EXPECT_FALSE(fs::exists(dir.path() / "out.partial"));
    return e.what();
  }
  return "(no error)";
}

std::string conversion_error(const TempDir& dir, const nlohmann::json& meta) {
  return conversion_error(dir, write_export(dir, meta));
}

TEST(ConvertRecord3d, MalformedMetadataNamesTheField) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot read EXR";
  nlohmann::json meta = metadata();
  meta.erase("K");
  EXPECT_NE(conversion_error(dir, meta).find("metadata.json: is missing 'K'"), std::string::npos);
  meta = metadata();
  meta.erase("fps");
  EXPECT_NE(conversion_error(dir, meta).find("metadata.json: is missing 'fps'"), std::string::npos);
  meta = metadata();
  meta["poses"][1].erase(6);
  EXPECT_NE(conversion_error(dir, meta).find(
                "metadata.json: poses[1]: must be [qx, qy, qz, qw, tx, ty, tz]"),
            std::string::npos);
  meta = metadata();
  meta["poses"][0][3] = 2.0;
  EXPECT_NE(conversion_error(dir, meta).find("poses[0]: quaternion qx qy qz qw is not unit"),
            std::string::npos);
  meta = metadata();
  meta["K"] = {kFx, 0, kCx, 0, kFx, kCy, 0, 0, 1};  // row-major
  EXPECT_NE(conversion_error(dir, meta).find("K: must be column-major"), std::string::npos);
  meta = metadata();
  meta["w"] = "64";
  EXPECT_NE(conversion_error(dir, meta).find("w: must be an integer"), std::string::npos);
  meta = metadata();
  meta["dw"] = 12;  // 12x12 depth against a 64x48 colour image
  EXPECT_NE(conversion_error(dir, meta).find("differ in aspect ratio"), std::string::npos);
  meta = metadata();
  meta["poses"] = nlohmann::json::array({meta["poses"][0]});
  EXPECT_NE(conversion_error(dir, meta).find("1.exr: frame 1 has no pose"), std::string::npos);

  const fs::path root = write_export(dir, metadata());
  std::ofstream(root / "metadata.json") << "{\n  \"w\": 64,\n  \"h\": 48,,\n}\n";
  const std::string syntax = conversion_error(dir, root);
  EXPECT_NE(syntax.find("metadata.json:3:"), std::string::npos) << syntax;
}

TEST(ConvertRecord3d, NoFrameWithValidDepthIsAnError) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot read EXR";
  const fs::path root = write_export(dir, metadata());
  for (int i = 0; i < 2; ++i)
    write_one_channel_exr(root / "depth" / (std::to_string(i) + ".exr"),
                          cv::Mat(kDepthHeight, kDepthWidth, CV_32FC1, cv::Scalar(0.0f)), "R");
  const std::string none = conversion_error(dir, root);
  EXPECT_NE(none.find("none of the 3 depth images holds a valid depth value"), std::string::npos)
      << none;
}

}  // namespace
}  // namespace lintel::testing
