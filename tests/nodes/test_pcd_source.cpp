// io.pcd_source and io.dataset_source on hand-made PCD files: single file, folder,
// dataset folder, bad paths, corrupt files, missing fields, organised clouds, and the
// bundled example dataset.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "graph/testing.hpp"
#include "node_test_utils.hpp"

namespace lintel {
namespace {

namespace fs = std::filesystem;
using graph::SourceHarness;
using testing::node_registry;
using testing::quoted;
using testing::TempDir;

// A cloud whose points encode `id` so tests can tell files apart: (id, 2 id, 3 id), ...
CloudXYZI tagged_cloud(float id, int points = 3) {
  CloudXYZI cloud;
  for (int i = 0; i < points; ++i) {
    pcl::PointXYZI p;
    p.x = id + static_cast<float>(i);
    p.y = 2 * id;
    p.z = 3 * id;
    p.intensity = 100 * id + static_cast<float>(i);
    cloud.push_back(p);
  }
  return cloud;
}

void save_xyzi(const fs::path& file, const CloudXYZI& cloud) {
  fs::create_directories(file.parent_path());
  ASSERT_EQ(pcl::io::savePCDFileBinary(file.string(), cloud), 0);
}

void save_xyz(const fs::path& file, const CloudXYZ& cloud) {
  fs::create_directories(file.parent_path());
  ASSERT_EQ(pcl::io::savePCDFileBinary(file.string(), cloud), 0);
}

std::string params(const fs::path& path, const std::string& extra = "") {
  return "{path: " + quoted(path) + (extra.empty() ? "" : ", " + extra) + "}";
}

// The constructor's message for a bad configuration.
std::string construction_error(const std::string& type, const std::string& params_yaml) {
  try {
    SourceHarness source(node_registry(), type, params_yaml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

void expect_contains(const std::string& text, const std::string& fragment) {
  EXPECT_NE(text.find(fragment), std::string::npos)
      << "message: " << text << "\nmissing: " << fragment;
}

// A scan stored in the base frame with its VIEWPOINT (PCL's sensor origin) set, as PCL and
// ROS tools write it: the VIEWPOINT becomes T_base_sensor and the points come out in that
// sensor frame, so that T_base_sensor * point is the stored point again.
TEST(PcdSource, BarePcdViewpointGivesTheSensorPose) {
  TempDir dir;
  CloudXYZI cloud = tagged_cloud(1);
  const Eigen::Quaternionf q(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitZ()) *
                             Eigen::AngleAxisf(-0.2f, Eigen::Vector3f::UnitY()));
  cloud.sensor_origin_ = Eigen::Vector4f(0.1f, -0.2f, 1.2f, 0.0f);
  cloud.sensor_orientation_ = q;
  save_xyzi(dir.path() / "scan.pcd", cloud);
  save_xyzi(dir.path() / "plain" / "scan.pcd", tagged_cloud(1));

  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path() / "scan.pcd"));
  ASSERT_TRUE(source.next());
  const Eigen::Isometry3d T = source.output<Pose>("T_base_sensor")->T;
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.1, -0.2, 1.2), 1e-6));
  EXPECT_TRUE(T.linear().isApprox(q.cast<double>().toRotationMatrix(), 1e-6));
  const auto moved = source.output<CloudXYZ>("cloud");
  ASSERT_EQ(moved->size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d back = T * (*moved)[i].getVector3fMap().cast<double>();
    // float points through a double transform and back: well under a micrometre at 3 m.
    EXPECT_LT((back - cloud[i].getVector3fMap().cast<double>()).norm(), 1e-5) << i;
  }

  // A given sensor_pose wins: the points are then taken as in the sensor frame already.
  SourceHarness posed(node_registry(), "io.pcd_source",
                      params(dir.path() / "scan.pcd", "sensor_pose: [0, 0, 1, 0, 0, 0]"));
  ASSERT_TRUE(posed.next());
  EXPECT_TRUE(posed.output<Pose>("T_base_sensor")
                  ->T.translation()
                  .isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  EXPECT_EQ((*posed.output<CloudXYZ>("cloud"))[2].x, 3.0f);

  // No VIEWPOINT (PCL writes the identity): identity, points as stored.
  SourceHarness plain(node_registry(), "io.pcd_source", params(dir.path() / "plain"));
  ASSERT_TRUE(plain.next());
  EXPECT_TRUE(plain.output<Pose>("T_base_sensor")->T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ((*plain.output<CloudXYZ>("cloud"))[2].x, 3.0f);
}

TEST(PcdSource, ReadsASingleFileAsOneFrameInTheBaseFrame) {
  TempDir dir;
  save_xyzi(dir.path() / "scan.pcd", tagged_cloud(1));
  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path() / "scan.pcd"));
  ASSERT_EQ(source.size(), 1u);
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().source, "scan.pcd");
  EXPECT_EQ(source.frame().frame, 0);
  const auto cloud = source.output<CloudXYZ>("cloud");  // default point_type xyz
  ASSERT_EQ(cloud->size(), 3u);
  EXPECT_EQ((*cloud)[2].x, 3.0f);  // exact: binary PCD stores the float bits
  EXPECT_EQ((*cloud)[2].y, 2.0f);
  EXPECT_TRUE(source.output<Pose>("T_base_sensor")->T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(source.next());
}

TEST(PcdSource, PointTypeXyziKeepsIntensityAndSensorPoseOverrides) {
  TempDir dir;
  save_xyzi(dir.path() / "scan.pcd", tagged_cloud(2));
  SourceHarness source(
      node_registry(), "io.pcd_source",
      params(dir.path() / "scan.pcd", "point_type: xyzi, sensor_pose: [1, 2, 3, 0, 0, 90]"));
  ASSERT_TRUE(source.next());
  const auto cloud = source.output<CloudXYZI>("cloud");
  EXPECT_EQ((*cloud)[1].intensity, 201.0f);
  const Eigen::Isometry3d T = source.output<Pose>("T_base_sensor")->T;
  // yaw 90 deg: sensor x is base y, then translated by (1, 2, 3).
  EXPECT_NEAR((T * Eigen::Vector3d(1, 0, 0) - Eigen::Vector3d(1, 3, 3)).norm(), 0, 1e-12);
}

TEST(PcdSource, ReadsAFolderInFileNameOrderIgnoringOtherFiles) {
  TempDir dir;
  save_xyzi(dir.path() / "b.pcd", tagged_cloud(2));
  save_xyzi(dir.path() / "a.pcd", tagged_cloud(1));
  save_xyzi(dir.path() / "c.pcd", tagged_cloud(3));
  dir.write("notes.txt", "not a cloud");
  fs::create_directories(dir.path() / "sub.pcd");  // a folder, not a file
  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path(), "point_type: xyzi"));
  ASSERT_EQ(source.size(), 3u);
  const std::vector<std::string> names = {"a.pcd", "b.pcd", "c.pcd"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    ASSERT_TRUE(source.next());
    EXPECT_EQ(source.frame().source, names[i]);
    EXPECT_EQ(source.frame().frame, static_cast<std::int64_t>(i));
    EXPECT_EQ((*source.output<CloudXYZI>("cloud"))[0].x, static_cast<float>(i + 1));
  }
  EXPECT_FALSE(source.next());
}

class DatasetFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    save_xyzi(dir.path() / "cloud/000005.pcd", tagged_cloud(5));
    save_xyzi(dir.path() / "cloud/000009.pcd", tagged_cloud(9));
    dir.write("sensor.yaml", testing::cloud_sensor_yaml("[0, 0, 1.2]", "[0, 0, 0]"));
    dir.write("frames.csv",
              "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n"
              "5,0.5,cloud/000005.pcd,,,,,0,0,0,0,0,0,1\n"
              "7,0.7,,,,,,0.2,0,0,0,0,0,1\n"
              "9,0.9,cloud/000009.pcd,,,,,0.4,0,0,0,0,0,1\n");
  }
  TempDir dir;
};

TEST_F(DatasetFolder, PcdSourceUsesFramesTimesAndSensorPose) {
  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path(), "point_type: xyzi"));
  ASSERT_EQ(source.size(), 3u);
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().frame, 5);
  EXPECT_EQ(source.frame().t, 0.5);
  EXPECT_EQ(source.frame().source, "cloud/000005.pcd");
  EXPECT_EQ((*source.output<CloudXYZI>("cloud"))[0].x, 5.0f);
  const Eigen::Isometry3d T = source.output<Pose>("T_base_sensor")->T;
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(0, 0, 1.2)).norm(), 0, 1e-12);
  // Frame 7 has no cloud file: that frame fails, the next one is read.
  try {
    source.next();
    FAIL() << "frame 7 without a cloud file did not fail";
  } catch (const graph::NodeError& e) {
    expect_contains(e.what(), "frames.csv:3: frame 7 has no cloud file");
  }
  EXPECT_EQ(source.frame().frame, 7);
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().frame, 9);
  EXPECT_EQ(source.frame().source, "cloud/000009.pcd");
  EXPECT_FALSE(source.next());
}

TEST_F(DatasetFolder, ExplicitSensorPoseBeatsSensorYaml) {
  SourceHarness source(node_registry(), "io.pcd_source",
                       params(dir.path(), "sensor_pose: [0, 0, 0.5, 0, 0, 0]"));
  ASSERT_TRUE(source.next());
  EXPECT_NEAR(source.output<Pose>("T_base_sensor")->T.translation().z(), 0.5, 1e-12);
}

TEST_F(DatasetFolder, DatasetSourceAddsOdometry) {
  SourceHarness source(node_registry(), "io.dataset_source",
                       params(dir.path(), "point_type: xyzi"));
  ASSERT_TRUE(source.next());
  EXPECT_TRUE(source.output<Pose>("T_world_base")->T.isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_THROW(source.next(), graph::NodeError);
  ASSERT_TRUE(source.next());
  EXPECT_NEAR(source.output<Pose>("T_world_base")->T.translation().x(), 0.4, 1e-12);
  EXPECT_NEAR(source.output<Pose>("T_base_sensor")->T.translation().z(), 1.2, 1e-12);
}

TEST_F(DatasetFolder, DatasetSourceGivesIdentityOdometryWhenAbsent) {
  dir.write("frames.csv", "frame,t,cloud,depth,color,left,right\n0,0,cloud/000005.pcd,,,,\n");
  SourceHarness source(node_registry(), "io.dataset_source", params(dir.path()));
  ASSERT_TRUE(source.next());
  EXPECT_TRUE(source.output<Pose>("T_world_base")->T.isApprox(Eigen::Isometry3d::Identity()));
}

TEST_F(DatasetFolder, BadDatasetIsAConfigurationError) {
  dir.write("sensor.yaml", "format: lintel-dataset\nversion: 7\nsensors: {}\n");
  expect_contains(construction_error("io.pcd_source", params(dir.path())),
                  "sensor.yaml:2: unsupported version 7");
}

TEST(PcdSource, RejectsMissingAndEmptyInputs) {
  EXPECT_EQ(construction_error("io.pcd_source", "{}"), "no input given: pass --input PATH");
  EXPECT_EQ(construction_error("io.dataset_source", "{}"), "no input given: pass --input PATH");
  TempDir dir;
  expect_contains(construction_error("io.pcd_source", params(dir.path() / "nope.pcd")),
                  "nope.pcd: input does not exist");
  dir.write("readme.txt", "no clouds here");
  expect_contains(construction_error("io.pcd_source", params(dir.path())), "no .pcd files");
  expect_contains(construction_error("io.dataset_source", params(dir.path())),
                  "not a dataset folder");
  expect_contains(construction_error("io.pcd_source", params(dir.path(), "sensor: cloud")),
                  "is not a dataset folder");
}

TEST(PcdSource, CorruptFileFailsOnlyItsFrame) {
  TempDir dir;
  save_xyzi(dir.path() / "a.pcd", tagged_cloud(1));
  save_xyzi(dir.path() / "b.pcd", tagged_cloud(2, 1000));
  save_xyzi(dir.path() / "c.pcd", tagged_cloud(3));
  // Truncate b.pcd in the middle of its binary data.
  fs::resize_file(dir.path() / "b.pcd", fs::file_size(dir.path() / "b.pcd") / 2);
  dir.write("d.pcd", "this is not a PCD file\n");
  save_xyzi(dir.path() / "e.pcd", tagged_cloud(5));

  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path()));
  ASSERT_TRUE(source.next());
  EXPECT_EQ(source.frame().source, "a.pcd");
  for (const char* bad : {"b.pcd", "d.pcd"}) {
    try {
      source.next();
      FAIL() << bad << " was read without error";
    } catch (const graph::NodeError& e) {
      expect_contains(e.what(), (dir.path() / bad).string());
    }
    EXPECT_EQ(source.frame().source, bad);
    ASSERT_TRUE(source.next());  // the source has moved past the bad file
    EXPECT_EQ((*source.output<CloudXYZ>("cloud"))[0].x, bad[0] == 'b' ? 3.0f : 5.0f);
  }
  EXPECT_FALSE(source.next());
}

TEST(PcdSource, MissingFieldNamesTheFileAndItsFields) {
  TempDir dir;
  CloudXYZ cloud;
  cloud.push_back(pcl::PointXYZ(1, 2, 3));
  save_xyz(dir.path() / "plain.pcd", cloud);
  SourceHarness xyzi(node_registry(), "io.pcd_source",
                     params(dir.path() / "plain.pcd", "point_type: xyzi"));
  try {
    xyzi.next();
    FAIL() << "xyzi accepted a file without intensity";
  } catch (const graph::NodeError& e) {
    expect_contains(e.what(), (dir.path() / "plain.pcd").string());
    expect_contains(e.what(), "needs an 'intensity' field, the file has: x y z");
  }
  SourceHarness xyzrgb(node_registry(), "io.pcd_source",
                       params(dir.path() / "plain.pcd", "point_type: xyzrgb"));
  EXPECT_THROW(xyzrgb.next(), graph::NodeError);
}

TEST(PcdSource, ReadsColour) {
  TempDir dir;
  CloudXYZRGB cloud;
  pcl::PointXYZRGB p;
  p.x = 1;
  p.y = p.z = 0;
  p.r = 10;
  p.g = 20;
  p.b = 30;
  cloud.push_back(p);
  fs::create_directories(dir.path());
  ASSERT_EQ(pcl::io::savePCDFileBinary((dir.path() / "rgb.pcd").string(), cloud), 0);
  SourceHarness source(node_registry(), "io.pcd_source",
                       params(dir.path() / "rgb.pcd", "point_type: xyzrgb"));
  ASSERT_TRUE(source.next());
  const auto out = source.output<CloudXYZRGB>("cloud");
  EXPECT_EQ((*out)[0].r, 10);
  EXPECT_EQ((*out)[0].g, 20);
  EXPECT_EQ((*out)[0].b, 30);
}

TEST(PcdSource, OrganisedCloudKeepsItsShapeAndNaNs) {
  TempDir dir;
  CloudXYZ cloud(3, 2);  // width 3, height 2
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = pcl::PointXYZ(static_cast<float>(i), 0, 1);
  cloud.at(1, 1) = pcl::PointXYZ(nan, nan, nan);  // column 1, row 1
  cloud.is_dense = false;
  save_xyz(dir.path() / "organised.pcd", cloud);
  SourceHarness source(node_registry(), "io.pcd_source", params(dir.path() / "organised.pcd"));
  ASSERT_TRUE(source.next());
  const auto out = source.output<CloudXYZ>("cloud");
  EXPECT_EQ(out->width, 3u);
  EXPECT_EQ(out->height, 2u);
  EXPECT_FALSE(out->is_dense);
  EXPECT_TRUE(std::isnan(out->at(1, 1).x));
  EXPECT_EQ(out->at(2, 1).x, 5.0f);
}

TEST(PcdSource, ReadsTheBundledExampleDataset) {
  const fs::path example = fs::path(LINTEL_SOURCE_DIR) / "examples" / "doorway_scan";
  if (!fs::exists(example)) GTEST_SKIP() << example << " not generated yet";
  SourceHarness source(node_registry(), "io.dataset_source", params(example, "point_type: xyzi"));
  ASSERT_EQ(source.size(), 3u);
  for (int frame = 0; frame < 3; ++frame) {
    ASSERT_TRUE(source.next());
    EXPECT_EQ(source.frame().frame, frame);
    const auto cloud = source.output<CloudXYZI>("cloud");
    EXPECT_GT(cloud->size(), 5000u);
    EXPECT_NEAR(source.output<Pose>("T_base_sensor")->T.translation().z(), 1.2, 1e-12);
    EXPECT_NEAR(source.output<Pose>("T_world_base")->T.translation().x(), 0.2 * frame, 1e-9);
  }
  EXPECT_FALSE(source.next());
}

}  // namespace
}  // namespace lintel
