// io.image_source and io.stereo_source: photos, photo folders, dataset cameras (size checks,
// undistortion) and the rectified-rig checks of stereo datasets.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

// A w x h image whose top-left pixel holds `value` in every channel (to tell files apart).
cv::Mat marked_image(int width, int height, int value) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(20, 40, 60));
  image.at<cv::Vec3b>(0, 0) = cv::Vec3b(value, value, value);
  return image;
}

std::string error_of(const std::string& type, const std::string& params) {
  try {
    SourceHarness source(node_registry(), type, params);
    while (source.next()) {
    }
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_contains(const std::string& text, const std::string& fragment) {
  EXPECT_NE(text.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << text;
}

std::string path_params(const std::filesystem::path& path, const std::string& more = "") {
  std::string yaml = "{path: " + quoted(path);
  if (!more.empty()) yaml += ", " + more;
  return yaml + "}";
}

TEST(ImageSource, ReadsAPhotoFolderInNameOrderAndSkipsOtherFiles) {
  TempDir dir;
  cv::imwrite((dir.path() / "b.png").string(), marked_image(64, 48, 2));
  cv::imwrite((dir.path() / "a.jpg").string(), marked_image(320, 200, 1));
  cv::Mat grey(30, 40, CV_8UC1, cv::Scalar(7));
  cv::imwrite((dir.path() / "c.PNG").string(), grey);
  dir.write("notes.txt", "not an image");

  SourceHarness source(node_registry(), "io.image_source", path_params(dir.path()));
  ASSERT_EQ(source.size(), 3u);
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().source, "a.jpg");
  EXPECT_EQ(source.output<Image>("image")->mat.size(), cv::Size(320, 200));
  EXPECT_FALSE(source.output<Camera>("camera")->known);
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().source, "b.png");
  EXPECT_EQ(source.frame().frame, 1);
  EXPECT_EQ(source.output<Image>("image")->mat.at<cv::Vec3b>(0, 0), cv::Vec3b(2, 2, 2));
  ASSERT_TRUE(source.next());
  const cv::Mat& third = source.output<Image>("image")->mat;
  EXPECT_EQ(third.type(), CV_8UC3);  // grey converted to BGR
  EXPECT_EQ(third.at<cv::Vec3b>(5, 5), cv::Vec3b(7, 7, 7));
  EXPECT_FALSE(source.next());
}

TEST(ImageSource, ACorruptPhotoFailsOnlyItsFrame) {
  TempDir dir;
  cv::imwrite((dir.path() / "a.png").string(), marked_image(16, 16, 1));
  std::vector<uchar> png;
  cv::imencode(".png", marked_image(64, 64, 3), png);
  {
    std::ofstream truncated(dir.path() / "b.png", std::ios::binary);
    truncated.write(reinterpret_cast<const char*>(png.data()), 40);
  }
  cv::imwrite((dir.path() / "c.png").string(), marked_image(16, 16, 3));
  SourceHarness source(node_registry(), "io.image_source", path_params(dir.path()));
  ASSERT_TRUE(source.next());
  try {
    source.next();
    FAIL() << "a truncated PNG must fail its frame";
  } catch (const graph::NodeError& e) {
    expect_contains(e.what(), "b.png");
    expect_contains(e.what(), "cannot decode");
  }
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().source, "c.png");
}

TEST(ImageSource, PhotoIntrinsicsGiveAKnownCameraOfEachPhotosSize) {
  TempDir dir;
  cv::imwrite((dir.path() / "a.png").string(), marked_image(100, 80, 1));
  SourceHarness source(node_registry(), "io.image_source",
                       path_params(dir.path() / "a.png", "intrinsics: [500, 501, 50, 40]"));
  ASSERT_TRUE(source.next());
  const auto camera = source.output<Camera>("camera");
  EXPECT_TRUE(camera->known);
  EXPECT_EQ(camera->fy, 501);
  EXPECT_EQ(camera->width, 100);
  EXPECT_EQ(camera->height, 80);
}

TEST(ImageSource, BadInputsNameWhatIsWrong) {
  TempDir dir;
  expect_contains(error_of("io.image_source", path_params(dir.path() / "nothing")),
                  "does not exist");
  expect_contains(error_of("io.image_source", path_params(dir.path())), "no image files");
  dir.write("scan.pcd", "x");
  expect_contains(error_of("io.image_source", path_params(dir.path() / "scan.pcd")),
                  "not an image file");
  expect_contains(error_of("io.image_source", "{}"), "--input");
}

// A dataset with a colour camera (and optionally a stereo pair) of 64 x 48 images.
void write_camera_dataset(const TempDir& dir, const std::string& sensors_yaml,
                          const std::string& row, int width = 64) {
  dir.write("sensor.yaml", "format: lintel-dataset\nversion: 1\nsensors:\n" + sensors_yaml);
  dir.write("frames.csv", "frame,t,cloud,depth,color,left,right\n" + row + "\n");
  std::filesystem::create_directories(dir.path() / "img");
  cv::imwrite((dir.path() / "img/c.png").string(), marked_image(width, 48, 5));
  cv::Mat right = marked_image(width, 48, 6);
  cv::imwrite((dir.path() / "img/r.png").string(), right);
}

const char* kColorSensor =
    "  color:\n    frame: cam\n    T_base_sensor: {xyz: [0.1, 0, 1], rpy_deg: [-90, 0, -90]}\n"
    "    intrinsics: {fx: 50, fy: 50, cx: 31.5, cy: 23.5, width: 64, height: 48}\n";

TEST(ImageSource, ReadsADatasetCameraWithIntrinsicsPoseAndSizeCheck) {
  TempDir dir;
  write_camera_dataset(dir, kColorSensor, "4,0.5,,,img/c.png,,");
  SourceHarness source(node_registry(), "io.image_source", path_params(dir.path()));
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().frame, 4);
  EXPECT_EQ(source.frame().source, "img/c.png");
  const auto camera = source.output<Camera>("camera");
  EXPECT_TRUE(camera->known);
  EXPECT_EQ(camera->fx, 50);
  EXPECT_NEAR(camera->T_base_camera.translation().x(), 0.1, 1e-12);

  TempDir wrong;
  write_camera_dataset(wrong, kColorSensor, "0,0,,,img/c.png,,", 80);
  const std::string error = error_of("io.image_source", path_params(wrong.path()));
  expect_contains(error, "c.png");
  expect_contains(error, "80x48");
  expect_contains(error, "64x48");
  expect_contains(error_of("io.image_source", path_params(dir.path(), "sensor: left")),
                  "no sensor 'left'");
}

TEST(ImageSource, UndistortsDatasetImagesAndHandsOnAPinholeCamera) {
  TempDir dir;
  std::string sensors = kColorSensor;
  sensors += "    distortion: [0.3, 0, 0, 0]\n";
  write_camera_dataset(dir, sensors, "0,0,,,img/c.png,,");
  // A white square off-centre: barrel-corrected, it moves; without undistortion it stays.
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::rectangle(image, cv::Rect(50, 36, 10, 8), cv::Scalar(255, 255, 255), cv::FILLED);
  cv::imwrite((dir.path() / "img/c.png").string(), image);

  SourceHarness undistorted(node_registry(), "io.image_source", path_params(dir.path()));
  ASSERT_TRUE(undistorted.next());
  EXPECT_TRUE(undistorted.output<Camera>("camera")->distortion.empty());
  SourceHarness raw(node_registry(), "io.image_source",
                    path_params(dir.path(), "undistort: false"));
  ASSERT_TRUE(raw.next());
  EXPECT_EQ(raw.output<Camera>("camera")->distortion.size(), 4u);
  const double difference = cv::norm(undistorted.output<Image>("image")->mat,
                                     raw.output<Image>("image")->mat, cv::NORM_L1);
  EXPECT_GT(difference, 255.0 * 10);
}

std::string stereo_sensors(const std::string& right_xyz,
                           const std::string& right_rpy = "[-90, 0, -90]",
                           const std::string& extra = "") {
  std::string yaml =
      "  left:\n    frame: l\n    T_base_sensor: {xyz: [0, 0.06, 1], rpy_deg: [-90, 0, -90]}\n"
      "    intrinsics: {fx: 50, fy: 50, cx: 31.5, cy: 23.5, width: 64, height: 48}\n"
      "    baseline_m: 0.12\n";
  yaml += "  right:\n    frame: r\n    T_base_sensor: {xyz: " + right_xyz;
  yaml += ", rpy_deg: " + right_rpy;
  yaml += "}\n    intrinsics: {fx: 50, fy: 50, cx: 31.5, cy: 23.5, width: 64, height: 48}\n";
  yaml += extra;
  return yaml;
}

TEST(StereoSource, ReadsRectifiedPairsWithTheRig) {
  TempDir dir;
  write_camera_dataset(dir, stereo_sensors("[0, -0.06, 1]"), "0,0,,,,img/c.png,img/r.png");
  SourceHarness source(node_registry(), "io.stereo_source", path_params(dir.path()));
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.output<Image>("left")->mat.at<cv::Vec3b>(0, 0), cv::Vec3b(5, 5, 5));
  EXPECT_EQ(source.output<Image>("right")->mat.at<cv::Vec3b>(0, 0), cv::Vec3b(6, 6, 6));
  const auto rig = source.output<StereoCamera>("stereo");
  EXPECT_NEAR(rig->baseline, 0.12, 1e-12);
  EXPECT_TRUE(rig->left.known);
  EXPECT_NEAR(rig->left.T_base_camera.translation().y(), 0.06, 1e-12);
}

TEST(StereoSource, RefusesPairsThatAreNotRectified) {
  TempDir rotated, wrong_side, wrong_baseline, distorted, missing;
  write_camera_dataset(rotated, stereo_sensors("[0, -0.06, 1]", "[-90, 0, -88]"),
                       "0,0,,,,img/c.png,img/r.png");
  expect_contains(error_of("io.stereo_source", path_params(rotated.path())), "rotated");
  write_camera_dataset(wrong_side, stereo_sensors("[0, 0.18, 1]"), "0,0,,,,img/c.png,img/r.png");
  expect_contains(error_of("io.stereo_source", path_params(wrong_side.path())), "+x axis");
  write_camera_dataset(wrong_baseline, stereo_sensors("[0, -0.07, 1]"),
                       "0,0,,,,img/c.png,img/r.png");
  expect_contains(error_of("io.stereo_source", path_params(wrong_baseline.path())),
                  "disagrees with the poses");
  write_camera_dataset(
      distorted,
      stereo_sensors("[0, -0.06, 1]", "[-90, 0, -90]", "    distortion: [0.1, 0, 0, 0]\n"),
      "0,0,,,,img/c.png,img/r.png");
  expect_contains(error_of("io.stereo_source", path_params(distorted.path())), "distortion");
  write_camera_dataset(missing, stereo_sensors("[0, -0.06, 1]"), "0,0,,,,img/c.png,");
  expect_contains(error_of("io.stereo_source", path_params(missing.path())), "no right file");
  expect_contains(error_of("io.stereo_source", path_params(missing.path() / "img")),
                  "not a dataset folder");
}

}  // namespace
}  // namespace lintel
