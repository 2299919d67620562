// The dataset folder reader (nodes/io/dataset.hpp): a complete dataset parses to the
// documented values, and every kind of bad input is rejected with a message naming the
// file and the line.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "node_test_utils.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::io {
namespace {

using testing::TempDir;

// Line numbers below refer to this text.
const std::string kSensorYaml =
    "format: lintel-dataset\n"                                                             // 1
    "version: 1\n"                                                                         // 2
    "description: two frames of a test room\n"                                             // 3
    "sensors:\n"                                                                           // 4
    "  cloud:\n"                                                                           // 5
    "    frame: laser\n"                                                                   // 6
    "    T_base_sensor: {xyz: [0, 0, 1.2], rpy_deg: [0, 0, 90]}\n"                         // 7
    "  color:\n"                                                                           // 8
    "    frame: camera_color_optical\n"                                                    // 9
    "    T_base_sensor: {xyz: [0.1, 0, 1.0], rpy_deg: [-90, 0, -90]}\n"                    // 10
    "    intrinsics: {fx: 525, fy: 526, cx: 319.5, cy: 239.5, width: 640, height: 480}\n"  // 11
    "    distortion: [0.1, -0.2, 0, 0, 0.05]\n"                                            // 12
    "  depth:\n"                                                                           // 13
    "    frame: camera_depth_optical\n"                                                    // 14
    "    T_base_sensor: {xyz: [0.1, 0, 1.0], rpy_deg: [-90, 0, -90]}\n"                    // 15
    "    intrinsics: {fx: 570, fy: 570, cx: 320, cy: 240, width: 640, height: 480}\n"      // 16
    "    depth_scale: 0.001\n"                                                             // 17
    "  right:\n"                                                                           // 18
    "    frame: right_optical\n"                                                           // 19
    "    T_base_sensor: {xyz: [0.1, -0.12, 1.0], rpy_deg: [-90, 0, -90]}\n"                // 20
    "    intrinsics: {fx: 400, fy: 400, cx: 320, cy: 240, width: 640, height: 480}\n"      // 21
    "    baseline_m: 0.12\n";                                                              // 22

const std::string kHeader = "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("'" + from + "' not in test text");
  return text.replace(at, from.size(), to);
}

class DatasetReader : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* file : {"cloud/000000.pcd", "cloud/000002.pcd", "depth/000000.png",
                             "color/000000.png", "right/000002.png"})
      dir.write(file, "");
  }
  void write(const std::string& sensor_yaml, const std::string& frames_csv) {
    dir.write("sensor.yaml", sensor_yaml);
    dir.write("frames.csv", frames_csv);
  }
  // Expects read_dataset to throw DatasetError whose message contains every fragment.
  void expect_error(const std::vector<std::string>& fragments) {
    try {
      read_dataset(dir.path());
      FAIL() << "read_dataset accepted bad input; expected: " << fragments.front();
    } catch (const DatasetError& e) {
      const std::string message = e.what();
      for (const auto& fragment : fragments)
        EXPECT_NE(message.find(fragment), std::string::npos)
            << "message: " << message << "\nmissing: " << fragment;
    }
  }
  std::string yaml_where(int line) const {
    return (dir.path() / "sensor.yaml").string() + ":" + std::to_string(line) + ": ";
  }
  std::string csv_where(int line) const {
    return (dir.path() / "frames.csv").string() + ":" + std::to_string(line) + ": ";
  }

  TempDir dir;
  const std::string good_frames =
      kHeader +
      "0,0.0,cloud/000000.pcd,depth/000000.png,color/000000.png,,,0,0,0,0,0,0,1\n"  // line 2
      "2,0.5,cloud/000002.pcd,,,,right/000002.png,0.2,0.1,0,0,0,0.7071068,0.7071068\n";
};

TEST_F(DatasetReader, ReadsEveryDocumentedField) {
  write(kSensorYaml, good_frames);
  ASSERT_TRUE(is_dataset_folder(dir.path()));
  const Dataset dataset = read_dataset(dir.path());
  ASSERT_EQ(dataset.sensors.size(), 4u);
  ASSERT_TRUE(dataset.has_odometry);

  // The cloud sensor: yaw 90 deg maps sensor x onto base y; then 1.2 m up.
  const SensorInfo& cloud = *dataset.find_sensor("cloud");
  EXPECT_EQ(cloud.frame, "laser");
  const Eigen::Vector3d ahead = cloud.T_base_sensor * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR((ahead - Eigen::Vector3d(0, 1, 1.2)).norm(), 0, 1e-12);
  EXPECT_FALSE(cloud.intrinsics.has_value());

  // Optical frame rpy [-90, 0, -90]: camera z (viewing direction) is base x (forward).
  const SensorInfo& color = *dataset.find_sensor("color");
  const Eigen::Vector3d view = color.T_base_sensor.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((view - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  ASSERT_TRUE(color.intrinsics.has_value());
  EXPECT_EQ(color.intrinsics->fx, 525);
  EXPECT_EQ(color.intrinsics->fy, 526);
  EXPECT_EQ(color.intrinsics->cx, 319.5);
  EXPECT_EQ(color.intrinsics->width, 640);
  EXPECT_EQ(color.intrinsics->height, 480);
  EXPECT_EQ(color.distortion, (std::vector<double>{0.1, -0.2, 0, 0, 0.05}));
  EXPECT_EQ(dataset.find_sensor("depth")->depth_scale, 0.001);
  EXPECT_EQ(dataset.find_sensor("right")->baseline_m, 0.12);

  ASSERT_EQ(dataset.frames.size(), 2u);
  const DatasetFrame& first = dataset.frames[0];
  EXPECT_EQ(first.frame, 0);
  EXPECT_EQ(first.t, 0.0);
  EXPECT_EQ(first.csv_line, 2);
  EXPECT_EQ(first.file("cloud"), "cloud/000000.pcd");
  EXPECT_EQ(first.file("depth"), "depth/000000.png");
  EXPECT_EQ(first.file("left"), "");
  ASSERT_TRUE(first.T_world_base.has_value());
  EXPECT_TRUE(first.T_world_base->isApprox(Eigen::Isometry3d::Identity()));

  const DatasetFrame& second = dataset.frames[1];
  EXPECT_EQ(second.frame, 2);
  EXPECT_EQ(second.t, 0.5);
  EXPECT_EQ(second.file("right"), "right/000002.png");
  // qz = qw = sqrt(1/2): 90 deg yaw; the 7-digit quaternion is normalised, so 1e-7.
  ASSERT_TRUE(second.T_world_base.has_value());
  const Eigen::Vector3d moved = *second.T_world_base * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR((moved - Eigen::Vector3d(0.2, 1.1, 0)).norm(), 0, 1e-7);
}

TEST_F(DatasetReader, OdometryColumnsAreOptionalAsAGroup) {
  write(kSensorYaml, "frame,t,cloud,depth,color,left,right\n0,0,cloud/000000.pcd,,,,\n");
  const Dataset dataset = read_dataset(dir.path());
  EXPECT_FALSE(dataset.has_odometry);
  EXPECT_FALSE(dataset.frames[0].T_world_base.has_value());

  // Within a file with odometry a row may leave all seven empty, but not only some.
  write(kSensorYaml, kHeader + "0,0,cloud/000000.pcd,,,,,,,,,,,\n");
  EXPECT_FALSE(read_dataset(dir.path()).frames[0].T_world_base.has_value());
  write(kSensorYaml, kHeader + "0,0,cloud/000000.pcd,,,,,1,2,3,,,,\n");
  expect_error({csv_where(2), "all given or all empty"});
}

TEST_F(DatasetReader, MissingFilesAreNamed) {
  dir.write("frames.csv", good_frames);
  expect_error({(dir.path() / "sensor.yaml").string(), "file not found"});

  TempDir other;
  other.write("sensor.yaml", kSensorYaml);
  EXPECT_FALSE(is_dataset_folder(other.path()));
  try {
    read_dataset(other.path());
    FAIL() << "accepted a dataset without frames.csv";
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find((other.path() / "frames.csv").string()), std::string::npos)
        << e.what();
  }
}

TEST_F(DatasetReader, RejectsUnknownKeysWithTheirLine) {
  write(replace(kSensorYaml, "    depth_scale: 0.001\n", "    depth_scal: 0.001\n"), good_frames);
  expect_error({yaml_where(17), "unknown key 'depth_scal'"});
  write(replace(kSensorYaml, "description:", "descripton:"), good_frames);
  expect_error({yaml_where(3), "unknown key 'descripton'"});
  write(replace(kSensorYaml, "{xyz: [0, 0, 1.2], rpy_deg: [0, 0, 90]}",
                "{xyz: [0, 0, 1.2], rpy: [0, 0, 90]}"),
        good_frames);
  expect_error({yaml_where(7), "unknown key 'rpy'"});
  write(replace(kSensorYaml, "  right:\n", "  thermal:\n"), good_frames);
  expect_error({yaml_where(18), "unknown sensor 'thermal'"});
}

TEST_F(DatasetReader, RejectsWrongFormatOrVersion) {
  write(replace(kSensorYaml, "version: 1", "version: 2"), good_frames);
  expect_error({yaml_where(2), "unsupported version 2"});
  write(replace(kSensorYaml, "format: lintel-dataset", "format: tum-rgbd"), good_frames);
  expect_error({yaml_where(1), "format must be 'lintel-dataset'"});
  write(replace(kSensorYaml, "version: 1\n", ""), good_frames);
  expect_error({"sensor.yaml", "missing 'version'"});
}

TEST_F(DatasetReader, RejectsBadIntrinsics) {
  write(replace(kSensorYaml, "fx: 525,", "fx: 0,"), good_frames);
  expect_error({yaml_where(11), "sensor 'color'.intrinsics.fx must be > 0"});
  write(replace(kSensorYaml, "fy: 570,", "fy: -570,"), good_frames);
  expect_error({yaml_where(16), "intrinsics.fy must be > 0"});
  write(replace(kSensorYaml, "width: 640, height: 480}\n    distortion",
                "width: 0, height: 480}\n    distortion"),
        good_frames);
  expect_error({yaml_where(11), "intrinsics.width must be > 0"});
  write(replace(kSensorYaml, "width: 640, height: 480}\n    baseline_m",
                "width: 640, height: -1}\n    baseline_m"),
        good_frames);
  expect_error({yaml_where(21), "intrinsics.height must be > 0"});
  write(replace(kSensorYaml, "cx: 319.5", "cx: abc"), good_frames);
  expect_error({yaml_where(11), "intrinsics.cx must be a finite number, got 'abc'"});
  write(
      replace(kSensorYaml,
              "    intrinsics: {fx: 525, fy: 526, cx: 319.5, cy: 239.5, width: 640, height: 480}\n",
              ""),
      good_frames);
  expect_error({yaml_where(9), "sensor 'color' is a camera and needs 'intrinsics'"});
}

TEST_F(DatasetReader, RejectsNonNumericCells) {
  write(kSensorYaml, kHeader + "0,abc,cloud/000000.pcd,,,,,,,,,,,\n");
  expect_error({csv_where(2), "column 't' must be a finite number, got 'abc'"});
  write(kSensorYaml, kHeader + "0,0,cloud/000000.pcd,,,,,1,2,x3,0,0,0,1\n");
  expect_error({csv_where(2), "column 'z' must be a finite number, got 'x3'"});
  write(kSensorYaml, kHeader + "zero,0,cloud/000000.pcd,,,,,,,,,,,\n");
  expect_error({csv_where(2), "frame number must be an integer >= 0, got 'zero'"});
}

TEST_F(DatasetReader, RejectsMissingDuplicateAndUnorderedFrames) {
  write(kSensorYaml, kHeader + "0,0,,,,,,,,,,,,\n,0.1,,,,,,,,,,,,\n");
  expect_error({csv_where(3), "frame number is missing"});
  write(kSensorYaml, kHeader + "0,0,,,,,,,,,,,,\n1,0.1,,,,,,,,,,,,\n1,0.2,,,,,,,,,,,,\n");
  expect_error({csv_where(4), "frame 1 appears twice (first on line 3)"});
  write(kSensorYaml, kHeader + "0,0,,,,,,,,,,,,\n2,0.1,,,,,,,,,,,,\n1,0.2,,,,,,,,,,,,\n");
  expect_error({csv_where(4), "frame 1 comes after frame 2"});
  write(kSensorYaml, kHeader + "0,1.0,,,,,,,,,,,,\n1,0.5,,,,,,,,,,,,\n");
  expect_error({csv_where(3), "earlier than the previous frame"});
}

TEST_F(DatasetReader, RejectsReferencesToMissingFiles) {
  write(kSensorYaml,
        kHeader + "0,0,cloud/000000.pcd,,,,,,,,,,,\n1,0.1,cloud/000009.pcd,,,,,,,,,,,\n");
  expect_error({csv_where(3), "cloud file 'cloud/000009.pcd' does not exist"});
  // A file column whose sensor sensor.yaml does not describe: its pose would be unknown.
  dir.write("left/000000.png", "");
  write(kSensorYaml, kHeader + "0,0,,,,left/000000.png,,,,,,,,\n");
  expect_error({csv_where(2), "column 'left' names a file", "describes no 'left' sensor"});
}

TEST_F(DatasetReader, RejectsMalformedRows) {
  write(kSensorYaml, "frame,time,cloud\n0,0,cloud/000000.pcd\n");
  expect_error({csv_where(1), "header must be"});
  write(kSensorYaml, kHeader + "0,0,cloud/000000.pcd\n");
  expect_error({csv_where(2), "expected 14 cells, got 3"});
  write(kSensorYaml, kHeader + "0,0,,,,,,0,0,0,0,0,0,2\n");
  expect_error({csv_where(2), "unit length"});
  write(kSensorYaml, kHeader);
  expect_error({"frames.csv", "no frames"});
}

TEST_F(DatasetReader, ToleratesWindowsLineEndingsAndATrailingBlankLine) {
  write(kSensorYaml, "frame,t,cloud,depth,color,left,right\r\n0,0,cloud/000000.pcd,,,,\r\n\r\n");
  EXPECT_EQ(read_dataset(dir.path()).frames.size(), 1u);
}

}  // namespace
}  // namespace lintel::io
