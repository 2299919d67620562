// Converters: image folders and depth recordings -> dataset folders that the strict dataset
// reader (nodes/io/dataset.hpp) reads back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/convert.hpp"
#include "nodes/io/dataset.hpp"
#include "tests/groundtruth/convert_test_support.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;
using groundtruth::ConvertError;

void write_images(const fs::path& folder, int count, bool labels) {
  fs::create_directories(folder);
  for (int i = 0; i < count; ++i) {
    const std::string stem = "shot_" + std::string(1, static_cast<char>('a' + i));
    cv::imwrite((folder / (stem + ".png")).string(),
                cv::Mat(48, 64, CV_8UC3, cv::Scalar(10 * i, 20, 30)));
    if (labels && i != 1) std::ofstream(folder / (stem + ".txt")) << "0 0.5 0.5 0.25 0.5\n";
  }
  if (labels) std::ofstream(folder / "classes.txt") << "door\nhandle\n";
}

TEST(ConvertImages, FolderWithLabelsReadsBackAsADataset) {
  TempDir dir;
  write_images(dir.path() / "photos", 3, true);
  const fs::path out = dir.path() / "dataset";
  ASSERT_EQ(groundtruth::convert_image_folder((dir.path() / "photos").string(), out.string(), ""),
            3);
  EXPECT_FALSE(fs::exists(dir.path() / "dataset.partial"));
  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_EQ(dataset.frames[2].file("color"), "color/000002.png");
  const io::SensorInfo* color = dataset.find_sensor("color");
  ASSERT_NE(color, nullptr);
  ASSERT_TRUE(color->intrinsics.has_value());
  EXPECT_EQ(color->intrinsics->width, 64);
  EXPECT_EQ(color->intrinsics->height, 48);
  EXPECT_DOUBLE_EQ(color->intrinsics->fx, 64);
  EXPECT_DOUBLE_EQ(color->intrinsics->cy, 24);
  EXPECT_TRUE(fs::exists(out / "labels" / "000000.txt"));
  EXPECT_FALSE(fs::exists(out / "labels" / "000001.txt"));  // that image had no label file
  EXPECT_EQ(read_text(out / "labels" / "000002.txt"), "0 0.5 0.5 0.25 0.5\n");
  EXPECT_EQ(read_text(out / "labels" / "classes.txt"), "door\nhandle\n");
  // The output exists now: a second conversion refuses to overwrite it.
  EXPECT_THROW(
      groundtruth::convert_image_folder((dir.path() / "photos").string(), out.string(), ""),
      ConvertError);
}

TEST(ConvertImages, IntrinsicsFromYaml) {
  TempDir dir;
  write_images(dir.path() / "photos", 2, false);
  const auto yaml =
      dir.write("cam.yaml",
                "intrinsics: {fx: 50, fy: 51, cx: 31.5, cy: 23.5, width: 64, height: 48}\n"
                "distortion: [0.1, -0.2, 0, 0, 0.05]\n"
                "T_base_sensor: {xyz: [0.1, 0, 1.2], rpy_deg: [-90, 0, -90]}\n");
  const fs::path out = dir.path() / "dataset";
  ASSERT_EQ(groundtruth::convert_image_folder((dir.path() / "photos").string(), out.string(),
                                              yaml.string()),
            2);
  const io::Dataset dataset = io::read_dataset(out);
  const io::SensorInfo* color = dataset.find_sensor("color");
  EXPECT_DOUBLE_EQ(color->intrinsics->fy, 51);
  EXPECT_EQ(color->distortion.size(), 5u);
  EXPECT_NEAR(color->T_base_sensor.translation().z(), 1.2, 1e-12);
  EXPECT_FALSE(fs::exists(out / "labels"));

  const auto bad = dir.write("bad.yaml", "fx: 50\nfy: 50\ncx: 1\ncy: 1\nfocal: 3\n");
  try {
    groundtruth::convert_image_folder((dir.path() / "photos").string(),
                                      (dir.path() / "d2").string(), bad.string());
    FAIL() << "expected ConvertError";
  } catch (const ConvertError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:5: unknown key 'focal'"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "d2.partial"));
}

// Three 16-bit depth frames; the camera (optical frame, default T_base_sensor rpy -90 0 -90)
// moves 1 m along its z (forward) per frame, starting away from the recording's origin.
TEST(ConvertDepth, PngDepthAndPosesReadBackWithRebasedOdometry) {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  for (int i = 0; i < 3; ++i)
    cv::imwrite((dir.path() / "depth" / (std::to_string(10 + i) + ".png")).string(),
                cv::Mat(4, 6, CV_16UC1, cv::Scalar(1500 + i)));
  // T_world_camera: optical frame looking along world x (R = base-from-optical), at x = 5 + i.
  std::string poses = "frame,t,x,y,z,qx,qy,qz,qw\n";
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Quaterniond q(R);
  for (int i = 0; i < 3; ++i)
    poses += std::to_string(10 + i) + "," + std::to_string(0.5 * i) + "," + std::to_string(5 + i) +
             ",2,1.3," + std::to_string(q.x()) + "," + std::to_string(q.y()) + "," +
             std::to_string(q.z()) + "," + std::to_string(q.w()) + "\n";
  poses += "99,9,0,0,0,0,0,0,1\n";  // a pose without an image is ignored
  const auto poses_csv = dir.write("poses.csv", poses);
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2.5\ncy: 1.5\n");
  const fs::path out = dir.path() / "dataset";
  ASSERT_EQ(groundtruth::convert_depth_folder(depth_input(dir.path() / "depth", yaml, poses_csv),
                                              out.string())
                .written,
            3);
  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 3u);
  EXPECT_EQ(dataset.frames[0].frame, 10);
  EXPECT_DOUBLE_EQ(dataset.frames[2].t, 1.0);
  const io::SensorInfo* depth = dataset.find_sensor("depth");
  ASSERT_NE(depth, nullptr);
  EXPECT_DOUBLE_EQ(*depth->depth_scale, 0.001);
  EXPECT_EQ(depth->intrinsics->width, 6);
  ASSERT_TRUE(dataset.has_odometry);
  EXPECT_TRUE(dataset.frames[0].T_world_base->isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  const Eigen::Vector3d moved = dataset.frames[2].T_world_base->translation();
  EXPECT_NEAR(moved.x(), 2.0, 1e-5);  // 2 m forward along base x
  EXPECT_NEAR(moved.y(), 0.0, 1e-5);
  EXPECT_NEAR(moved.z(), 0.0, 1e-5);
  const cv::Mat copied = cv::imread((out / "depth" / "000011.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(copied.type(), CV_16UC1);
  EXPECT_EQ(copied.at<std::uint16_t>(0, 0), 1501);
}

TEST(ConvertDepth, ExrMetresBecomeMillimetres) {
  ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 1);
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  cv::Mat metres(2, 3, CV_32FC1, cv::Scalar(2.345f));
  metres.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  bool written = false;
  try {
    written = cv::imwrite((dir.path() / "depth" / "0.exr").string(), metres);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) GTEST_SKIP() << "this OpenCV cannot write EXR";
  const auto poses_csv = dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 1.5\ncy: 1\n");
  const fs::path out = dir.path() / "dataset";
  ASSERT_EQ(groundtruth::convert_depth_folder(depth_input(dir.path() / "depth", yaml, poses_csv),
                                              out.string())
                .written,
            1);
  const cv::Mat mm = cv::imread((out / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(mm.at<std::uint16_t>(0, 0), 0);  // NaN: no return
  EXPECT_EQ(mm.at<std::uint16_t>(1, 2), 2345);
}

// The ConvertError a depth conversion gives, or "(no error)" when it succeeds.
std::string conversion_error(const fs::path& depth_dir, const fs::path& yaml,
                             const fs::path& poses_csv, const fs::path& out) {
  try {
    groundtruth::convert_depth_folder(depth_input(depth_dir, yaml, poses_csv), out.string());
  } catch (const ConvertError& e) {
    return e.what();
  }
  return "(no error)";
}

// Depth with a different value in every pixel (1.000 m + 1 mm per pixel) and one NaN.
cv::Mat ramp_metres(int rows, int cols) {
  cv::Mat metres(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) metres.at<float>(r, c) = 1.0f + 0.001f * (r * cols + c);
  metres.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
  return metres;
}

// Every pixel of `metres` (NaN -> 0) is in the converted frame, in millimetres.
void expect_millimetres(const fs::path& png, const cv::Mat& metres) {
  const cv::Mat mm = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mm.type(), CV_16UC1) << png;
  ASSERT_EQ(mm.size(), metres.size());
  for (int r = 0; r < mm.rows; ++r)
    for (int c = 0; c < mm.cols; ++c) {
      const float m = metres.at<float>(r, c);
      EXPECT_EQ(mm.at<std::uint16_t>(r, c), std::isnan(m) ? 0 : std::lround(m * 1000.0))
          << "pixel " << r << "," << c;
    }
}

// Issue: a one-channel EXR (channel R, Record3D) decodes as three channels with the data in the
// third; reading the first wrote all-zero depth for every frame.
TEST(ConvertDepth, OneChannelExrNamedRRoundTripsItsValues) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot write and read EXR";
  fs::create_directories(dir.path() / "depth");
  const cv::Mat metres = ramp_metres(4, 5);
  write_one_channel_exr(dir.path() / "depth" / "0.exr", metres, "R");
  write_one_channel_exr(dir.path() / "depth" / "1.exr", metres + 0.5f, "R");
  const cv::Mat decoded =
      cv::imread((dir.path() / "depth" / "0.exr").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(decoded.empty()) << "the hand-written EXR does not decode";
  const auto poses_csv =
      dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n1,0.1,0,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2\ncy: 1.5\n");
  const fs::path out = dir.path() / "dataset";
  const auto result = groundtruth::convert_depth_folder(
      depth_input(dir.path() / "depth", yaml, poses_csv), out.string());
  EXPECT_EQ(result.written, 2);
  EXPECT_TRUE(result.dropped.empty());
  expect_millimetres(out / "depth" / "000000.png", metres);
  expect_millimetres(out / "depth" / "000001.png", metres + 0.5f);
}

// Writes `image` as depth/0.exr with one pose and a small camera, converts it and returns the
// dataset folder.
fs::path convert_exr(const TempDir& dir, const cv::Mat& image) {
  fs::create_directories(dir.path() / "depth");
  EXPECT_TRUE(cv::imwrite((dir.path() / "depth" / "0.exr").string(), image));
  const auto poses_csv = dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 2\ncy: 1.5\n");
  const fs::path out = dir.path() / "dataset";
  EXPECT_EQ(groundtruth::convert_depth_folder(depth_input(dir.path() / "depth", yaml, poses_csv),
                                              out.string())
                .written,
            1);
  return out;
}

TEST(ConvertDepth, ThreeChannelExrWithDataInOneChannelIsThatChannelAndColourIsRefused) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot write and read EXR";
  const cv::Mat metres = ramp_metres(3, 4);
  const cv::Mat zero = cv::Mat::zeros(metres.size(), CV_32FC1);
  cv::Mat bgr;
  cv::merge(std::vector<cv::Mat>{zero, metres, zero}, bgr);  // data in G only
  expect_millimetres(convert_exr(dir, bgr) / "depth" / "000000.png", metres);

  const auto poses_csv = dir.path() / "poses.csv";
  const auto yaml = dir.path() / "cam.yaml";
  cv::merge(std::vector<cv::Mat>{metres, metres + 1.0f, zero}, bgr);  // two channels differ
  ASSERT_TRUE(cv::imwrite((dir.path() / "depth" / "0.exr").string(), bgr));
  const std::string colour =
      conversion_error(dir.path() / "depth", yaml, poses_csv, dir.path() / "colour");
  EXPECT_NE(colour.find("0.exr: EXR whose colour channels hold different data"), std::string::npos)
      << colour;
  EXPECT_FALSE(fs::exists(dir.path() / "colour"));
}

// A four-channel EXR (BGRA) holds depth in one colour channel; alpha is not data.
TEST(ConvertDepth, FourChannelExrIgnoresAlpha) {
  TempDir dir;
  if (!have_exr(dir)) GTEST_SKIP() << "this OpenCV cannot write and read EXR";
  const cv::Mat metres = ramp_metres(3, 4);
  const cv::Mat zero = cv::Mat::zeros(metres.size(), CV_32FC1);
  const cv::Mat alpha(metres.size(), CV_32FC1, cv::Scalar(1.0f));
  cv::Mat bgra;
  cv::merge(std::vector<cv::Mat>{zero, zero, metres, alpha}, bgra);  // data in R
  const fs::path out = convert_exr(dir, bgra);
  const cv::Mat decoded =
      cv::imread((dir.path() / "depth" / "0.exr").string(), cv::IMREAD_UNCHANGED);
  if (decoded.channels() != 4) GTEST_SKIP() << "this OpenCV drops the alpha channel";
  expect_millimetres(out / "depth" / "000000.png", metres);
}

TEST(ConvertDepth, FramesWithoutValidDepthAreDroppedAndNamed) {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  cv::imwrite((dir.path() / "depth" / "0.png").string(), cv::Mat(2, 2, CV_16UC1, cv::Scalar(0)));
  cv::imwrite((dir.path() / "depth" / "1.png").string(), cv::Mat(2, 2, CV_16UC1, cv::Scalar(900)));
  const auto poses_csv =
      dir.write("poses.csv", "frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n1,0.1,1,0,0,0,0,0,1\n");
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 1\ncy: 1\n");
  const fs::path out = dir.path() / "dataset";
  const auto result = groundtruth::convert_depth_folder(
      depth_input(dir.path() / "depth", yaml, poses_csv), out.string());
  EXPECT_EQ(result.written, 1);
  ASSERT_EQ(result.dropped.size(), 1u);
  EXPECT_NE(result.dropped[0].find("0.png"), std::string::npos);
  const io::Dataset dataset = io::read_dataset(out);
  ASSERT_EQ(dataset.frames.size(), 1u);
  EXPECT_EQ(dataset.frames[0].frame, 1);
  // The world is re-based to the first frame written, not the dropped one.
  EXPECT_TRUE(dataset.frames[0].T_world_base->isApprox(Eigen::Isometry3d::Identity(), 1e-9));

  cv::imwrite((dir.path() / "depth" / "1.png").string(), cv::Mat(2, 2, CV_16UC1, cv::Scalar(0)));
  const std::string none =
      conversion_error(dir.path() / "depth", yaml, poses_csv, dir.path() / "none");
  EXPECT_NE(none.find("none of the 2 depth images holds a valid depth value"), std::string::npos)
      << none;
  EXPECT_FALSE(fs::exists(dir.path() / "none"));
}

TEST(ConvertDepth, BadPosesAreNamedWithTheirLine) {
  TempDir dir;
  fs::create_directories(dir.path() / "depth");
  cv::imwrite((dir.path() / "depth" / "0.png").string(), cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000)));
  cv::imwrite((dir.path() / "depth" / "1.png").string(), cv::Mat(2, 2, CV_16UC1, cv::Scalar(1000)));
  const auto yaml = dir.write("cam.yaml", "fx: 5\nfy: 5\ncx: 1\ncy: 1\n");
  auto message = [&](const std::string& poses) {
    return conversion_error(dir.path() / "depth", yaml, dir.write("poses.csv", poses),
                            dir.path() / "out");
  };
  EXPECT_NE(message("frame,x,y\n").find("poses.csv:1: header must be"), std::string::npos);
  EXPECT_NE(message("frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n1,0,0,0,0,0,0,0,2\n")
                .find("poses.csv:3: quaternion"),
            std::string::npos);
  EXPECT_NE(
      message("frame,t,x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,0,0,1\n").find("1.png: frame 1 has no row"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
  EXPECT_FALSE(fs::exists(dir.path() / "out.partial"));
}

}  // namespace
}  // namespace lintel::testing
