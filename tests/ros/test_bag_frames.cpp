// The bag reader (ros/frames.hpp, BagFrames) on bags from write_dataset_bag: the tiny dataset
// comes back frame for frame in every family (points, pixels, intrinsics, poses, stamps), and
// each broken bag of bag_fixtures.hpp gives the error it should: a RosError from the
// constructor when no frame can be read, a failed frame naming topic and cause otherwise.
// C++17 like the fixtures (the test program includes ROS headers elsewhere).
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"
#include "ros/bag_writer.hpp"
#include "ros/frames.hpp"
#include "tests/ros/bag_fixtures.hpp"

namespace lintel::ros1 {
namespace {

namespace fs = std::filesystem;
using testing::TempFolder;

std::vector<RosFrame> all_frames(BagFrames& frames) {
  std::vector<RosFrame> out;
  while (std::optional<RosFrame> f = frames.next()) out.push_back(std::move(*f));
  return out;
}

double max_abs_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

// The message of the RosError the constructor throws, or "" when it opens.
std::string open_error(const fs::path& bag, Family family, const Topics& topics = default_topics(),
                       const std::string& point_type = "xyzi") {
  try {
    BagFrames frames(bag.string(), family, topics, point_type);
  } catch (const RosError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class BagFramesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bag_ = testing::good_bag(temp_.path());
    dataset_ = io::read_dataset(temp_.path() / "dataset");
  }
  TempFolder temp_;
  fs::path bag_;
  io::Dataset dataset_;
};

TEST_F(BagFramesTest, CloudFamilyGivesTheDatasetsCloudsPosesAndOdometry) {
  BagFrames frames(bag_.string(), Family::Cloud, default_topics(), "xyzi");
  ASSERT_EQ(frames.size(), std::optional<std::size_t>(3));
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    const RosFrame& f = got[k];
    ASSERT_EQ(f.error, "") << "frame " << k;
    EXPECT_NEAR(f.t, 1.7e9 + 0.1 * static_cast<double>(k), 1e-6);
    ASSERT_EQ(f.cloud.type, &graph::port_type<CloudXYZI>());
    const auto& cloud = *std::static_pointer_cast<const CloudXYZI>(f.cloud.data);
    pcl::PointCloud<pcl::PointXYZI> file;
    ASSERT_EQ(
        pcl::io::loadPCDFile((dataset_.root / dataset_.frames[k].file("cloud")).string(), file), 0);
    ASSERT_EQ(cloud.width, file.width);
    ASSERT_EQ(cloud.height, file.height);
    for (std::size_t i = 0; i < file.size(); ++i) {
      const float a[4] = {cloud[i].x, cloud[i].y, cloud[i].z, cloud[i].intensity};
      const float b[4] = {file[i].x, file[i].y, file[i].z, file[i].intensity};
      EXPECT_EQ(std::memcmp(a, b, sizeof a), 0) << "frame " << k << " point " << i;
    }
    EXPECT_LT(max_abs_difference(f.T_base_sensor, dataset_.sensors.at("cloud").T_base_sensor),
              1e-9);
    ASSERT_TRUE(f.T_world_base);
    EXPECT_LT(max_abs_difference(*f.T_world_base, *dataset_.frames[k].T_world_base), 1e-9);
  }
  EXPECT_EQ(frames.stats().failed, 0u);
  EXPECT_EQ(frames.stats().out_of_order, 0u);
}

TEST_F(BagFramesTest, RgbdFamilyGivesThePngsAndCameras) {
  BagFrames frames(bag_.string(), Family::Rgbd, default_topics(), "xyz");
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    const RosFrame& f = got[k];
    ASSERT_EQ(f.error, "") << "frame " << k;
    const cv::Mat depth = cv::imread((dataset_.root / dataset_.frames[k].file("depth")).string(),
                                     cv::IMREAD_UNCHANGED);
    const cv::Mat color = cv::imread((dataset_.root / dataset_.frames[k].file("color")).string(),
                                     cv::IMREAD_UNCHANGED);
    ASSERT_EQ(f.depth.type(), CV_16UC1);
    EXPECT_EQ(cv::norm(f.depth, depth, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(f.depth_scale, 0.001);
    EXPECT_EQ(cv::norm(f.color, color, cv::NORM_INF), 0.0);
    for (const auto& [camera, name] :
         {std::pair<const Camera&, const char*>{f.color_camera, "color"},
          {f.depth_camera, "depth"}}) {
      const io::SensorInfo& sensor = dataset_.sensors.at(name);
      EXPECT_TRUE(camera.known) << name;
      EXPECT_EQ(camera.fx, sensor.intrinsics->fx) << name;
      EXPECT_EQ(camera.fy, sensor.intrinsics->fy) << name;
      EXPECT_EQ(camera.cx, sensor.intrinsics->cx) << name;
      EXPECT_EQ(camera.cy, sensor.intrinsics->cy) << name;
      EXPECT_EQ(camera.width, sensor.intrinsics->width) << name;
      EXPECT_LT(max_abs_difference(camera.T_base_camera, sensor.T_base_sensor), 1e-9) << name;
    }
    std::vector<double> distortion = dataset_.sensors.at("color").distortion;
    EXPECT_EQ(f.color_camera.distortion, distortion);
  }
}

TEST_F(BagFramesTest, StereoFamilyGivesThePairAndTheBaseline) {
  BagFrames frames(bag_.string(), Family::Stereo, default_topics(), "xyz");
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].error, "") << "frame " << k;
    EXPECT_NEAR(got[k].baseline_m, 0.12, 1e-12);
    EXPECT_EQ(got[k].left_camera.fx, 5.0);
    const cv::Mat left = cv::imread((dataset_.root / dataset_.frames[k].file("left")).string(),
                                    cv::IMREAD_GRAYSCALE);
    cv::Mat left_channels[3];
    cv::split(got[k].left, left_channels);
    EXPECT_EQ(cv::norm(left_channels[0], left, cv::NORM_INF), 0.0);
  }
}

// (a) no CameraInfo: families that need intrinsics refuse the bag at once, naming the topic
// looked for and the parameter that chooses another; the image family reads bare images.
TEST(BrokenBags, WithoutCameraInfo) {
  TempFolder temp;
  const fs::path bag = testing::bag_without_camera_info(temp.path());
  const std::string rgbd = open_error(bag, Family::Rgbd);
  EXPECT_TRUE(contains(rgbd, "no sensor_msgs/CameraInfo for /camera/color/image_raw")) << rgbd;
  EXPECT_TRUE(contains(rgbd, "color_info_topic")) << rgbd;
  const std::string stereo = open_error(bag, Family::Stereo);
  EXPECT_TRUE(contains(stereo, "no sensor_msgs/CameraInfo for /stereo/left/image_rect")) << stereo;

  BagFrames image(bag.string(), Family::Image, default_topics(), "xyz");
  const std::vector<RosFrame> got = all_frames(image);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].error, "");
  EXPECT_FALSE(got[0].color_camera.known);
}

// (b) depth encoding "yuv422": every RGB-D frame fails, naming the topic and the encoding.
TEST(BrokenBags, UnknownDepthEncoding) {
  TempFolder temp;
  const fs::path bag = testing::bag_with_unknown_depth_encoding(temp.path());
  BagFrames frames(bag.string(), Family::Rgbd, default_topics(), "xyz");
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (const RosFrame& f : got) {
    EXPECT_TRUE(contains(f.error,
                         "/camera/depth/image_raw: depth encoding 'yuv422' is not "
                         "supported"))
        << f.error;
    EXPECT_TRUE(f.depth.empty());
  }
  EXPECT_EQ(frames.stats().failed, 3u);
}

// (c) no /tf_static: the sensor frame is not connected to base_link; every frame fails naming
// the missing transform and the frames tf has.
TEST(BrokenBags, WithoutTfStatic) {
  TempFolder temp;
  const fs::path bag = testing::bag_without_tf_static(temp.path());
  BagFrames frames(bag.string(), Family::Cloud, default_topics(), "xyzi");
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (const RosFrame& f : got)
    EXPECT_TRUE(contains(f.error, "no tf transform base_link <- laser")) << f.error;
  EXPECT_EQ(frames.stats().failed, 3u);
}

// (d) one stamp going back on the primary topic: that message is skipped and counted, the
// others come through in order.
TEST(BrokenBags, StampGoingBackOnThePrimaryTopic) {
  TempFolder temp;
  const fs::path bag = testing::bag_with_stamp_going_back(temp.path());
  BagFrames frames(bag.string(), Family::Cloud, default_topics(), "xyzi");
  EXPECT_EQ(frames.size(), std::optional<std::size_t>(2));
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].error, "");
  EXPECT_EQ(got[1].error, "");
  EXPECT_LT(got[0].t, got[1].t);
  EXPECT_EQ(frames.stats().out_of_order, 1u);
  EXPECT_TRUE(contains(frames.stats().summary(), "1 out-of-order")) << frames.stats().summary();
}

// (e) a bag cut to 60 %: refused at once, naming the bag and the repair.
TEST(BrokenBags, Truncated) {
  TempFolder temp;
  const fs::path bag = testing::truncated_bag(temp.path());
  const std::string error = open_error(bag, Family::Cloud);
  EXPECT_TRUE(contains(error, bag.string())) << error;
  EXPECT_TRUE(contains(error, "rosbag reindex")) << error;
}

// (f) PointCloud2 without x, y, z: every frame fails naming the topic and the missing field.
TEST(BrokenBags, CloudWithoutXyzFields) {
  TempFolder temp;
  const fs::path bag = testing::bag_cloud_without_xyz(temp.path());
  BagFrames frames(bag.string(), Family::Cloud, default_topics(), "xyzi");
  const std::vector<RosFrame> got = all_frames(frames);
  ASSERT_EQ(got.size(), 3u);
  for (const RosFrame& f : got) {
    EXPECT_TRUE(contains(f.error, "/points")) << f.error;
    EXPECT_TRUE(contains(f.error, "'x'")) << f.error;
    EXPECT_FALSE(f.cloud.data);
  }
}

}  // namespace
}  // namespace lintel::ros1
