// io.rgbd_source on small hand-written dataset folders: pass-through when depth and colour
// share intrinsics and pose, z-buffered reprojection when they do not, per-frame failures that
// name the file, and configuration errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

using graph::SourceHarness;
using testing::node_registry;
using testing::quoted;
using testing::TempDir;

constexpr int kWidth = 80, kHeight = 60;

// sensor.yaml with a colour camera at the base origin and a depth camera at `depth_xyz`
// (optical frames, no rotation), both fx = fy = 100 at the image centre.
std::string sensor_yaml(const std::string& depth_xyz, bool with_scale = true,
                        int depth_width = kWidth) {
  std::string yaml = "format: lintel-dataset\nversion: 1\nsensors:\n";
  yaml += "  depth:\n    frame: camera_depth_optical\n    T_base_sensor: {xyz: " + depth_xyz +
          ", rpy_deg: [0, 0, 0]}\n";
  yaml += "    intrinsics: {fx: 100, fy: 100, cx: 39.5, cy: 29.5, width: " +
          std::to_string(depth_width) + ", height: 60}\n";
  if (with_scale) yaml += "    depth_scale: 0.001\n";
  yaml +=
      "  color:\n    frame: camera_color_optical\n    T_base_sensor: {xyz: [0, 0, 0], rpy_deg: [0, "
      "0, 0]}\n";
  yaml += "    intrinsics: {fx: 100, fy: 100, cx: 39.5, cy: 29.5, width: 80, height: 60}\n";
  return yaml;
}

// A dataset of `frames` frames; depth frame i is `depth_mm` (uint16 millimetres).
void write_dataset(const TempDir& dir, const std::string& yaml,
                   const std::vector<cv::Mat>& depth_mm) {
  dir.write("sensor.yaml", yaml);
  std::filesystem::create_directories(dir.path() / "depth");
  std::filesystem::create_directories(dir.path() / "color");
  std::string csv = "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";
  for (std::size_t i = 0; i < depth_mm.size(); ++i) {
    const std::string name = "00000" + std::to_string(i) + ".png";
    cv::imwrite((dir.path() / "depth" / name).string(), depth_mm[i]);
    cv::imwrite((dir.path() / "color" / name).string(),
                cv::Mat(kHeight, kWidth, CV_8UC3, cv::Scalar(10, 20, 30)));
    csv += std::to_string(i) + "," + std::to_string(0.1 * static_cast<double>(i)) + ",,depth/" +
           name + ",color/" + name + ",,," + std::to_string(i) + ",0,0,0,0,0,1\n";
  }
  dir.write("frames.csv", csv);
}

cv::Mat flat_mm(int value, int width = kWidth) {
  return cv::Mat(kHeight, width, CV_16UC1, cv::Scalar(value));
}

std::string params_for(const TempDir& dir) {
  return "{path: " + quoted(dir.path()) + "}";
}

TEST(RgbdSource, SharedCameraPassesDepthThroughInMetres) {
  TempDir dir;
  cv::Mat depth = flat_mm(1500);
  depth.at<std::uint16_t>(10, 20) = 0;  // no return
  write_dataset(dir, sensor_yaml("[0, 0, 0]"), {depth, flat_mm(2500)});
  SourceHarness source(node_registry(), "io.rgbd_source", params_for(dir));
  ASSERT_EQ(source.size(), 2u);
  ASSERT_TRUE(source.next());
  const auto d = source.output<Depth>("depth");
  ASSERT_EQ(d->metres.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(d->metres.at<float>(30, 40), 1.5f);
  EXPECT_EQ(d->metres.at<float>(10, 20), 0.0f);
  EXPECT_EQ(source.output<Image>("color")->mat.size(), cv::Size(kWidth, kHeight));
  const auto camera = source.output<Camera>("camera");
  EXPECT_TRUE(camera->known);
  EXPECT_EQ(camera->fx, 100);
  ASSERT_TRUE(source.next());
  EXPECT_FLOAT_EQ(source.output<Depth>("depth")->metres.at<float>(0, 0), 2.5f);
  EXPECT_NEAR(source.output<Pose>("T_world_base")->T.translation().x(), 1.0, 1e-12);
  EXPECT_FALSE(source.next());
}

// Depth camera 5 cm to the right of the colour camera: a wall at 2 m lands 100 * 0.05 / 2 =
// 2.5 px to the right in the colour image; a patch at 1 m in front of it moves 5 px, and where
// the two collide the nearer one wins.
TEST(RgbdSource, OffsetDepthCameraIsReprojectedWithAZBuffer) {
  TempDir dir;
  cv::Mat depth = flat_mm(2000);
  depth(cv::Rect(30, 20, 10, 10)).setTo(1000);  // columns 30..39 at 1 m
  write_dataset(dir, sensor_yaml("[0.05, 0, 0]"), {depth});
  SourceHarness source(node_registry(), "io.rgbd_source", params_for(dir) + "");
  ASSERT_TRUE(source.next());
  const cv::Mat& out = source.output<Depth>("depth")->metres;
  ASSERT_EQ(out.size(), cv::Size(kWidth, kHeight));
  // Depth pixel u lands at u + 100 * 0.05 / z: the patch's columns 30..39 at 35..44.
  for (int u = 35; u <= 44; ++u) EXPECT_FLOAT_EQ(out.at<float>(25, u), 1.0f) << u;
  EXPECT_NEAR(out.at<float>(50, 60), 2.0f, 1e-6);
  EXPECT_EQ(out.at<float>(50, 0), 0.0f);  // left of the first reprojected wall column: no depth
  // Colour columns 45..: the wall only (the patch's shadow is at 32..34, columns the wall pixels
  // behind the patch would have filled).
  EXPECT_NEAR(out.at<float>(25, 46), 2.0f, 1e-6);
  EXPECT_EQ(out.at<float>(25, 33), 0.0f);
}

// A phone's depth beside its colour camera: the same pose, a quarter of the resolution (20 x
// 15 px, K scaled). Each colour pixel takes the depth pixel its ray falls in: colour pixel u
// maps to depth pixel round(25 (u - 39.5) / 100 + 9.5) = round((u - 1.5) / 4), so colour
// columns 0..5 read depth columns 0..1 and the value steps where that rounding does.
TEST(RgbdSource, CoLocatedLowResolutionDepthIsResampledToTheColourCamera) {
  TempDir dir;
  std::string yaml = "format: lintel-dataset\nversion: 1\nsensors:\n";
  yaml +=
      "  depth:\n    frame: camera_depth_optical\n    T_base_sensor: {xyz: [0, 0, 0], "
      "rpy_deg: [0, 0, 0]}\n";
  yaml += "    intrinsics: {fx: 25, fy: 25, cx: 9.5, cy: 7, width: 20, height: 15}\n";
  yaml += "    depth_scale: 0.001\n";
  yaml +=
      "  color:\n    frame: camera_color_optical\n    T_base_sensor: {xyz: [0, 0, 0], "
      "rpy_deg: [0, 0, 0]}\n";
  yaml += "    intrinsics: {fx: 100, fy: 100, cx: 39.5, cy: 29.5, width: 80, height: 60}\n";
  cv::Mat depth(15, 20, CV_16UC1);
  for (int v = 0; v < 15; ++v)
    for (int u = 0; u < 20; ++u) depth.at<std::uint16_t>(v, u) = 1000 + 10 * u + v;
  write_dataset(dir, yaml, {depth});
  SourceHarness source(node_registry(), "io.rgbd_source", params_for(dir));
  ASSERT_TRUE(source.next());
  const cv::Mat& out = source.output<Depth>("depth")->metres;
  ASSERT_EQ(out.size(), cv::Size(kWidth, kHeight));
  for (int v = 0; v < kHeight; ++v)
    for (int u = 0; u < kWidth; ++u) {
      const long du = std::lround(25.0 * (u - 39.5) / 100.0 + 9.5);
      const long dv = std::lround(25.0 * (v - 29.5) / 100.0 + 7.0);
      ASSERT_GE(du, 0);
      ASSERT_LT(du, 20);
      ASSERT_GE(dv, 0);
      ASSERT_LT(dv, 15);
      ASSERT_FLOAT_EQ(out.at<float>(v, u), 0.001f * static_cast<float>(1000 + 10 * du + dv))
          << u << "," << v;
    }
  // Every colour pixel has depth: no holes, unlike the reprojection of separate cameras.
  EXPECT_EQ(cv::countNonZero(out), kWidth * kHeight);
}

TEST(RgbdSource, CorruptOrMisSizedDepthFailsOnlyItsFrame) {
  TempDir dir;
  write_dataset(dir, sensor_yaml("[0, 0, 0]"),
                {flat_mm(1000), flat_mm(1000), flat_mm(1000, 40), flat_mm(1000)});
  std::vector<uchar> png;
  cv::imencode(".png", flat_mm(1000), png);
  {
    std::ofstream truncated(dir.path() / "depth" / "000001.png",
                            std::ios::binary | std::ios::trunc);
    truncated.write(reinterpret_cast<const char*>(png.data()), 40);
  }
  SourceHarness source(node_registry(), "io.rgbd_source", params_for(dir));
  ASSERT_TRUE(source.next());
  try {
    source.next();
    FAIL() << "a truncated depth PNG must fail its frame";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("000001.png"), std::string::npos) << e.what();
  }
  try {
    source.next();
    FAIL() << "a 40-pixel-wide depth image must fail its frame";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("000002.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("40x60"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(source.next());
  EXPECT_FLOAT_EQ(source.output<Depth>("depth")->metres.at<float>(0, 0), 1.0f);
}

std::string construction_error(const TempDir& dir) {
  try {
    SourceHarness source(node_registry(), "io.rgbd_source", params_for(dir));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RgbdSource, DatasetsWithoutDepthOrScaleAreRefused) {
  TempDir no_scale;
  write_dataset(no_scale, sensor_yaml("[0, 0, 0]", false), {flat_mm(1000)});
  EXPECT_NE(construction_error(no_scale).find("depth_scale"), std::string::npos)
      << construction_error(no_scale);

  TempDir no_depth;
  write_dataset(no_depth, sensor_yaml("[0, 0, 0]"), {flat_mm(1000)});
  std::string yaml = sensor_yaml("[0, 0, 0]");
  yaml = yaml.substr(0, yaml.find("  depth:")) + yaml.substr(yaml.find("  color:"));
  no_depth.write("sensor.yaml", yaml);
  const std::string error = construction_error(no_depth);
  EXPECT_NE(error.find("depth"), std::string::npos) << error;
  EXPECT_EQ(error.find("(no error)"), std::string::npos);
}

}  // namespace
}  // namespace lintel
