// write_dataset_bag (ros/bag_writer.hpp): the tiny dataset of bag_fixtures.hpp written as a bag
// and read back with rosbag::View: message counts and types per topic, clouds point for point
// against the PCD, images pixel for pixel against the PNG, CameraInfo against sensor.yaml,
// /tf_static against T_base_sensor, Odometry and /tf against frames.csv, stamps, options and
// errors; and `lintel sim --bag`. C++17: includes Debian's ROS 1 headers (shared/ros1.md).
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cv_bridge/cv_bridge.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "nodes/io/dataset.hpp"
#include "ros/bag_writer.hpp"
#include "tests/ros/bag_fixtures.hpp"

namespace lintel::ros1 {
namespace {

namespace fs = std::filesystem;
using testing::TempFolder;
using testing::write_tiny_dataset;

template <class Message>
std::vector<Message> read_topic(const fs::path& bag_path, const std::string& topic) {
  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  std::vector<Message> messages;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    auto message = m.instantiate<Message>();
    if (!message) ADD_FAILURE() << topic << " holds " << m.getDataType();
    if (message) messages.push_back(*message);
  }
  return messages;
}

// topic -> (type, count)
std::map<std::string, std::pair<std::string, std::size_t>> bag_topics(const fs::path& bag_path) {
  rosbag::Bag bag(bag_path.string(), rosbag::bagmode::Read);
  std::map<std::string, std::pair<std::string, std::size_t>> topics;
  for (const rosbag::MessageInstance& m : rosbag::View(bag)) {
    auto& entry = topics[m.getTopic()];
    entry.first = m.getDataType();
    ++entry.second;
  }
  return topics;
}

Eigen::Isometry3d isometry_of(const geometry_msgs::Vector3& t, const geometry_msgs::Quaternion& q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).toRotationMatrix();
  T.translation() = Eigen::Vector3d(t.x, t.y, t.z);
  return T;
}

std::string run(const std::string& command, int* exit_code) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return output;
}

class BagWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dataset_ = write_tiny_dataset(temp_.path() / "dataset");
    bag_ = temp_.path() / "tiny.bag";
    summary_ = write_dataset_bag(dataset_, bag_);
    truth_ = io::read_dataset(dataset_);
  }

  TempFolder temp_;
  fs::path dataset_, bag_;
  BagWriteSummary summary_;
  io::Dataset truth_;
  const Topics topics_ = default_topics();
};

TEST_F(BagWriterTest, WritesEveryTopicOncePerFrameAndTfStaticOnce) {
  const std::map<std::string, std::pair<std::string, std::size_t>> expected = {
      {topics_.cloud, {"sensor_msgs/PointCloud2", 3}},
      {topics_.depth, {"sensor_msgs/Image", 3}},
      {topics_.depth_info, {"sensor_msgs/CameraInfo", 3}},
      {topics_.color, {"sensor_msgs/Image", 3}},
      {topics_.color_info, {"sensor_msgs/CameraInfo", 3}},
      {topics_.left, {"sensor_msgs/Image", 3}},
      {topics_.left_info, {"sensor_msgs/CameraInfo", 3}},
      {topics_.right, {"sensor_msgs/Image", 3}},
      {topics_.right_info, {"sensor_msgs/CameraInfo", 3}},
      {topics_.odom, {"nav_msgs/Odometry", 3}},
      {"/tf", {"tf2_msgs/TFMessage", 3}},
      {"/tf_static", {"tf2_msgs/TFMessage", 1}},
  };
  EXPECT_EQ(bag_topics(bag_), expected);
  EXPECT_EQ(summary_.frames, 3u);
  ASSERT_EQ(summary_.messages.size(), expected.size());
  for (const auto& [topic, type_count] : expected)
    EXPECT_EQ(summary_.messages.at(topic), type_count.second) << topic;
  EXPECT_NE(summary_.text().find("3 frames: "), std::string::npos) << summary_.text();
  EXPECT_NE(summary_.text().find("/tf_static 1"), std::string::npos) << summary_.text();
  EXPECT_FALSE(fs::exists(temp_.path() / "tiny.bag.part"));
}

TEST_F(BagWriterTest, CloudPointsEqualThePcdExactly) {
  const auto clouds = read_topic<sensor_msgs::PointCloud2>(bag_, topics_.cloud);
  ASSERT_EQ(clouds.size(), 3u);
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    const sensor_msgs::PointCloud2& message = clouds[k];
    std::vector<std::string> fields;
    for (const auto& field : message.fields) fields.push_back(field.name);
    EXPECT_EQ(fields, (std::vector<std::string>{"x", "y", "z", "intensity"}));
    EXPECT_EQ(message.width, static_cast<unsigned>(testing::kTinyCloudWidth));
    EXPECT_EQ(message.height, static_cast<unsigned>(testing::kTinyCloudHeight));
    EXPECT_EQ(message.header.frame_id, "laser");

    pcl::PointCloud<pcl::PointXYZI> read, file;
    pcl::fromROSMsg(message, read);
    ASSERT_EQ(pcl::io::loadPCDFile(dataset_.string() + "/" + truth_.frames[k].file("cloud"), file),
              0);
    ASSERT_EQ(read.size(), file.size());
    int nan_points = 0;
    for (std::size_t i = 0; i < file.size(); ++i) {
      const float got[4] = {read[i].x, read[i].y, read[i].z, read[i].intensity};
      const float want[4] = {file[i].x, file[i].y, file[i].z, file[i].intensity};
      EXPECT_EQ(std::memcmp(got, want, sizeof got), 0) << "frame " << k << " point " << i;
      nan_points += std::isnan(file[i].x) ? 1 : 0;
    }
    EXPECT_EQ(nan_points, 1);  // the NaN point travelled as NaN, at its place
  }
}

TEST_F(BagWriterTest, DepthPixelsEqualThePngInMillimetres) {
  const auto images = read_topic<sensor_msgs::Image>(bag_, topics_.depth);
  ASSERT_EQ(images.size(), 3u);
  for (std::size_t k = 0; k < images.size(); ++k) {
    EXPECT_EQ(images[k].encoding, "16UC1");
    EXPECT_EQ(images[k].header.frame_id, "camera_depth_optical");
    const cv::Mat got = cv_bridge::toCvCopy(images[k])->image;
    const cv::Mat png =
        cv::imread(dataset_.string() + "/" + truth_.frames[k].file("depth"), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_16UC1);
    ASSERT_EQ(got.type(), CV_16UC1);
    ASSERT_EQ(got.size(), png.size());
    EXPECT_EQ(cv::countNonZero(got != png), 0) << "frame " << k;
  }
}

TEST_F(BagWriterTest, ColourAsBgr8AndGreyAsMono8EqualThePng) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"color", "bgr8"}, {"left", "mono8"}, {"right", "mono8"}};
  for (const auto& [sensor, encoding] : cases) {
    const std::string topic = sensor == "color"  ? topics_.color
                              : sensor == "left" ? topics_.left
                                                 : topics_.right;
    const auto images = read_topic<sensor_msgs::Image>(bag_, topic);
    ASSERT_EQ(images.size(), 3u) << topic;
    for (std::size_t k = 0; k < images.size(); ++k) {
      EXPECT_EQ(images[k].encoding, encoding) << topic;
      EXPECT_EQ(images[k].header.frame_id, truth_.sensors.at(sensor).frame);
      const cv::Mat got = cv_bridge::toCvCopy(images[k])->image;
      const cv::Mat png =
          cv::imread(dataset_.string() + "/" + truth_.frames[k].file(sensor), cv::IMREAD_UNCHANGED);
      ASSERT_EQ(got.type(), png.type()) << topic;
      ASSERT_EQ(got.size(), png.size()) << topic;
      EXPECT_EQ(cv::norm(got, png, cv::NORM_INF), 0.0) << topic << " frame " << k;
    }
  }
}

TEST_F(BagWriterTest, CameraInfoEqualsSensorYaml) {
  const std::vector<std::pair<std::string, std::string>> cases = {{"depth", topics_.depth_info},
                                                                  {"color", topics_.color_info},
                                                                  {"left", topics_.left_info},
                                                                  {"right", topics_.right_info}};
  for (const auto& [name, topic] : cases) {
    const io::SensorInfo& sensor = truth_.sensors.at(name);
    const io::CameraIntrinsics& k = *sensor.intrinsics;
    const auto infos = read_topic<sensor_msgs::CameraInfo>(bag_, topic);
    ASSERT_EQ(infos.size(), 3u) << topic;
    for (const sensor_msgs::CameraInfo& info : infos) {
      EXPECT_EQ(info.header.frame_id, sensor.frame);
      EXPECT_EQ(info.width, static_cast<unsigned>(k.width));
      EXPECT_EQ(info.height, static_cast<unsigned>(k.height));
      const std::array<double, 9> K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
      EXPECT_EQ(std::vector<double>(info.K.begin(), info.K.end()),
                std::vector<double>(K.begin(), K.end()))
          << topic;
      const double tx = name == "right" ? -k.fx * 0.12 : 0.0;
      const std::array<double, 12> P = {k.fx, 0, k.cx, tx, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
      for (std::size_t i = 0; i < 12; ++i)
        EXPECT_NEAR(info.P[i], P[i], 1e-12) << topic << " P" << i;
      EXPECT_EQ(info.distortion_model, "plumb_bob");
      std::vector<double> D = sensor.distortion;
      D.resize(5, 0.0);
      EXPECT_EQ(info.D, D) << topic;
    }
  }
  // The colour camera is the one with distortion: the test above compared real numbers.
  EXPECT_EQ(truth_.sensors.at("color").distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(read_topic<sensor_msgs::CameraInfo>(bag_, topics_.right_info)[0].P[3], -0.6);
}

TEST_F(BagWriterTest, TfStaticHoldsEveryTBaseSensorOnceAtTheFirstStampLatched) {
  rosbag::Bag bag(bag_.string(), rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery("/tf_static"));
  ASSERT_EQ(view.size(), 1u);
  const rosbag::MessageInstance instance = *view.begin();
  ASSERT_TRUE(instance.getConnectionHeader());
  EXPECT_EQ(instance.getConnectionHeader()->at("latching"), "1");
  EXPECT_EQ(instance.getTime(), ros::Time(1700000000, 0));
  const auto tf = instance.instantiate<tf2_msgs::TFMessage>();
  ASSERT_TRUE(tf);
  ASSERT_EQ(tf->transforms.size(), truth_.sensors.size());
  std::map<std::string, Eigen::Isometry3d> by_frame;
  for (const auto& transform : tf->transforms) {
    EXPECT_EQ(transform.header.frame_id, "base_link");
    EXPECT_EQ(transform.header.stamp, ros::Time(1700000000, 0));
    by_frame[transform.child_frame_id] =
        isometry_of(transform.transform.translation, transform.transform.rotation);
  }
  for (const auto& [name, sensor] : truth_.sensors) {
    ASSERT_EQ(by_frame.count(sensor.frame), 1u) << sensor.frame;
    EXPECT_TRUE(by_frame[sensor.frame].matrix().isApprox(sensor.T_base_sensor.matrix(), 1e-9))
        << name << ":\n"
        << by_frame[sensor.frame].matrix() << "\nwant\n"
        << sensor.T_base_sensor.matrix();
    EXPECT_LT(
        (by_frame[sensor.frame].matrix() - sensor.T_base_sensor.matrix()).cwiseAbs().maxCoeff(),
        1e-9)
        << name;
  }
}

TEST_F(BagWriterTest, OdometryAndTfEqualFramesCsv) {
  const auto odometry = read_topic<nav_msgs::Odometry>(bag_, topics_.odom);
  const auto tf = read_topic<tf2_msgs::TFMessage>(bag_, "/tf");
  ASSERT_EQ(odometry.size(), 3u);
  ASSERT_EQ(tf.size(), 3u);
  for (std::size_t k = 0; k < odometry.size(); ++k) {
    const Eigen::Isometry3d& want = *truth_.frames[k].T_world_base;
    const nav_msgs::Odometry& o = odometry[k];
    EXPECT_EQ(o.header.frame_id, "odom");
    EXPECT_EQ(o.child_frame_id, "base_link");
    geometry_msgs::Vector3 position;
    position.x = o.pose.pose.position.x;
    position.y = o.pose.pose.position.y;
    position.z = o.pose.pose.position.z;
    const Eigen::Isometry3d got = isometry_of(position, o.pose.pose.orientation);
    EXPECT_LT((got.matrix() - want.matrix()).cwiseAbs().maxCoeff(), 1e-9) << "frame " << k;
    EXPECT_GT(want.translation().norm() + Eigen::AngleAxisd(want.rotation()).angle(),
              k == 0 ? -1.0 : 0.1);  // frames 1 and 2 really move

    ASSERT_EQ(tf[k].transforms.size(), 1u);
    const auto& t = tf[k].transforms[0];
    EXPECT_EQ(t.header.frame_id, "odom");
    EXPECT_EQ(t.child_frame_id, "base_link");
    EXPECT_EQ(t.header.stamp, o.header.stamp);
    EXPECT_LT((isometry_of(t.transform.translation, t.transform.rotation).matrix() - want.matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-9);
  }
}

TEST_F(BagWriterTest, StampsAreTheOffsetPlusFrameTimeToTheNanosecond) {
  const auto clouds = read_topic<sensor_msgs::PointCloud2>(bag_, topics_.cloud);
  const auto infos = read_topic<sensor_msgs::CameraInfo>(bag_, topics_.color_info);
  ASSERT_EQ(clouds.size(), 3u);
  for (std::size_t k = 0; k < clouds.size(); ++k) {
    const ros::Time want(1700000000, static_cast<std::uint32_t>(100000000 * k));
    EXPECT_EQ(clouds[k].header.stamp, want) << "frame " << k;
    EXPECT_EQ(infos[k].header.stamp, want) << "frame " << k;
  }
  rosbag::Bag bag(bag_.string(), rosbag::bagmode::Read);
  rosbag::View view(bag);
  EXPECT_EQ(view.getBeginTime(), ros::Time(1700000000, 0));
  EXPECT_EQ(view.getEndTime(), ros::Time(1700000000, 200000000));
}

TEST(BagWriter, OptionsChooseOffsetTopicsFramesAndCompression) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset");
  BagWriteOptions options;
  options.stamp_offset_s = 100.25;
  options.lz4 = false;
  options.topics.cloud = "/velodyne_points";
  options.topics.base_frame = "base_footprint";
  options.topics.world_frame = "map";
  const fs::path bag = temp.path() / "options.bag";
  write_dataset_bag(dataset, bag, options);

  const auto clouds = read_topic<sensor_msgs::PointCloud2>(bag, "/velodyne_points");
  ASSERT_EQ(clouds.size(), 3u);
  EXPECT_EQ(clouds[1].header.stamp, ros::Time(100, 350000000));
  EXPECT_TRUE(read_topic<sensor_msgs::PointCloud2>(bag, "/points").empty());
  const auto odometry = read_topic<nav_msgs::Odometry>(bag, "/odom");
  ASSERT_EQ(odometry.size(), 3u);
  EXPECT_EQ(odometry[0].header.frame_id, "map");
  EXPECT_EQ(odometry[0].child_frame_id, "base_footprint");
  const auto tf_static = read_topic<tf2_msgs::TFMessage>(bag, "/tf_static");
  ASSERT_EQ(tf_static.size(), 1u);
  EXPECT_EQ(tf_static[0].transforms.at(0).header.frame_id, "base_footprint");

  // Chunk headers name their compression: "none" here, "lz4" by default.
  const auto bag_bytes = [](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_NE(bag_bytes(bag).find("compression=none"), std::string::npos);
  EXPECT_EQ(bag_bytes(bag).find("compression=lz4"), std::string::npos);
  const fs::path lz4 = temp.path() / "lz4.bag";
  write_dataset_bag(dataset, lz4);
  EXPECT_NE(bag_bytes(lz4).find("compression=lz4"), std::string::npos);
}

TEST(BagWriter, DepthIsFloatMetresWhenTheScaleIsNotMillimetres) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset", 0.0002);
  const fs::path bag = temp.path() / "depth.bag";
  write_dataset_bag(dataset, bag);
  const auto images = read_topic<sensor_msgs::Image>(bag, default_topics().depth);
  ASSERT_EQ(images.size(), 3u);
  EXPECT_EQ(images[0].encoding, "32FC1");
  const cv::Mat metres = cv_bridge::toCvCopy(images[0])->image;
  const cv::Mat png = cv::imread((dataset / "depth" / "000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(metres.type(), CV_32FC1);
  ASSERT_EQ(metres.size(), png.size());
  int no_return = 0;
  for (int v = 0; v < png.rows; ++v) {
    for (int u = 0; u < png.cols; ++u) {
      const std::uint16_t raw = png.at<std::uint16_t>(v, u);
      const float got = metres.at<float>(v, u);
      if (raw == 0) {
        EXPECT_TRUE(std::isnan(got)) << u << "," << v;  // REP 118: no return is NaN
        ++no_return;
      } else {
        EXPECT_FLOAT_EQ(got, static_cast<float>(raw * 0.0002)) << u << "," << v;
      }
    }
  }
  EXPECT_EQ(no_return, 1);
}

// The message of a failed write, or "" when it did not throw RosError.
std::string write_error(const fs::path& dataset, const fs::path& bag) {
  try {
    write_dataset_bag(dataset, bag);
  } catch (const RosError& e) {
    return e.what();
  }
  return "";
}

TEST(BagWriter, AnUnreadableImageNamesItsFileAndFrameAndLeavesNoBag) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset");
  std::ofstream(dataset / "color" / "000001.png") << "not a png";
  const fs::path bag = temp.path() / "broken.bag";
  const std::string error = write_error(dataset, bag);
  EXPECT_NE(error.find("color/000001.png: cannot read the image"), std::string::npos) << error;
  EXPECT_NE(error.find("frames.csv:3 (frame 1)"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(bag));
  EXPECT_FALSE(fs::exists(temp.path() / "broken.bag.part"));
}

TEST(BagWriter, ACorruptCloudNamesItsFile) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset");
  fs::resize_file(dataset / "cloud" / "000002.pcd", 200);  // header kept, points cut
  const std::string error = write_error(dataset, temp.path() / "broken.bag");
  EXPECT_NE(error.find("cloud/000002.pcd"), std::string::npos) << error;
  EXPECT_NE(error.find("(frame 2)"), std::string::npos) << error;
}

TEST(BagWriter, DatasetErrorsKeepTheReadersFileAndLine) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset");
  std::ofstream(dataset / "frames.csv", std::ios::app) << "7,0.05,cloud/000000.pcd,,,,,,,,,,,\n";
  const std::string error = write_error(dataset, temp.path() / "broken.bag");
  EXPECT_NE(error.find("frames.csv:5"), std::string::npos) << error;
  EXPECT_NE(write_error(temp.path() / "missing", temp.path() / "b.bag"), "");
}

TEST(BagWriter, DistortionWithoutARosModelIsRefused) {
  TempFolder temp;
  const fs::path dataset = write_tiny_dataset(temp.path() / "dataset");
  std::string yaml;
  {
    std::ifstream in(dataset / "sensor.yaml");
    yaml.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string five = "[0.1, -0.2, 0.001, -0.002, 0.05]";
  ASSERT_NE(yaml.find(five), std::string::npos);
  yaml.replace(yaml.find(five), five.size(), "[0.1, -0.2, 0, 0, 0.05, 0, 0, 0, 0.001, 0, 0, 0]");
  std::ofstream(dataset / "sensor.yaml") << yaml;
  const std::string error = write_error(dataset, temp.path() / "broken.bag");
  EXPECT_NE(error.find("sensor.yaml: sensor color has 12 distortion coefficients"),
            std::string::npos)
      << error;
}

TEST(BagWriter, FixturesBreakWhatTheySay) {
  TempFolder temp;
  const auto topics = bag_topics(testing::bag_without_camera_info(temp.path() / "a"));
  EXPECT_EQ(topics.count(default_topics().color_info), 0u);
  EXPECT_EQ(topics.count(default_topics().depth_info), 0u);
  EXPECT_EQ(topics.at(default_topics().color).second, 3u);

  const auto depth = read_topic<sensor_msgs::Image>(
      testing::bag_with_unknown_depth_encoding(temp.path() / "b"), default_topics().depth);
  ASSERT_EQ(depth.size(), 3u);
  EXPECT_EQ(depth[0].encoding, "yuv422");
  EXPECT_EQ(depth[0].data.size(), std::size_t{depth[0].step} * depth[0].height);

  EXPECT_EQ(bag_topics(testing::bag_without_tf_static(temp.path() / "c")).count("/tf_static"), 0u);

  const auto clouds = read_topic<sensor_msgs::PointCloud2>(
      testing::bag_with_stamp_going_back(temp.path() / "d"), default_topics().cloud);
  ASSERT_EQ(clouds.size(), 3u);
  EXPECT_LT(clouds[2].header.stamp, clouds[0].header.stamp);

  const fs::path truncated = testing::truncated_bag(temp.path() / "e");
  EXPECT_NEAR(static_cast<double>(fs::file_size(truncated)),
              0.6 * static_cast<double>(fs::file_size(temp.path() / "e" / "good.bag")), 1.0);
  EXPECT_THROW(rosbag::Bag(truncated.string(), rosbag::bagmode::Read), rosbag::BagException);

  const auto no_xyz = read_topic<sensor_msgs::PointCloud2>(
      testing::bag_cloud_without_xyz(temp.path() / "f"), default_topics().cloud);
  ASSERT_EQ(no_xyz.size(), 3u);
  ASSERT_EQ(no_xyz[0].fields.size(), 1u);
  EXPECT_EQ(no_xyz[0].fields[0].name, "intensity");
}

TEST(LintelSim, BagOptionWritesTheSimulatedDatasetAsABag) {
  TempFolder temp;
  const fs::path out = temp.path() / "sim";
  const fs::path bag = temp.path() / "sim.bag";
  std::ostringstream command;
  command << LINTEL_BINARY << " sim " << LINTEL_SOURCE_DIR
          << "/sim/scenarios/stereo_close_range.yaml --frames 2 -q --out " << out << " --bag "
          << bag;
  int exit_code = -1;
  const std::string output = run(command.str(), &exit_code);
  ASSERT_EQ(exit_code, 0) << output;
  EXPECT_NE(output.find("2 frames: /odom 2, /stereo/left/camera_info 2, /stereo/left/image_rect 2"),
            std::string::npos)
      << output;
  const auto topics = bag_topics(bag);
  EXPECT_EQ(topics.at("/stereo/left/image_rect").second, 2u);
  EXPECT_EQ(topics.at("/stereo/right/camera_info").second, 2u);
  EXPECT_EQ(topics.at("/tf_static").second, 1u);
  const auto right = read_topic<sensor_msgs::CameraInfo>(bag, "/stereo/right/camera_info");
  const io::Dataset dataset = io::read_dataset(out);
  EXPECT_NEAR(-right[0].P[3] / right[0].P[0], *dataset.sensors.at("right").baseline_m, 1e-12);
}

}  // namespace
}  // namespace lintel::ros1
