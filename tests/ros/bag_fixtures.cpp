// The tiny dataset, its bag and the broken bags of tests/ros/bag_fixtures.hpp. C++17: includes
// Debian's ROS 1 headers (shared/ros1.md).
#include "tests/ros/bag_fixtures.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "ros/bag_writer.hpp"

namespace lintel::ros1::testing {
namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

void write_png(const fs::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image)) throw std::runtime_error("cannot write " + file.string());
}

// Frame k's images differ from each other and from frame to frame, so a mix-up shows.
cv::Mat depth_image(int k) {
  cv::Mat depth(kTinyHeight, kTinyWidth, CV_16UC1);
  for (int v = 0; v < kTinyHeight; ++v)
    for (int u = 0; u < kTinyWidth; ++u)
      depth.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(1000 + 100 * k + 10 * v + u);
  depth.at<std::uint16_t>(2, 3) = 0;  // no return
  return depth;
}

cv::Mat color_image(int k) {
  cv::Mat color(kTinyHeight, kTinyWidth, CV_8UC3);
  for (int v = 0; v < kTinyHeight; ++v)
    for (int u = 0; u < kTinyWidth; ++u)
      color.at<cv::Vec3b>(v, u) =
          cv::Vec3b(static_cast<std::uint8_t>(10 * u + k), static_cast<std::uint8_t>(20 * v),
                    static_cast<std::uint8_t>(200 - k));
  return color;
}

cv::Mat grey_image(int k, int shift) {
  cv::Mat grey(kTinyHeight, kTinyWidth, CV_8UC1);
  for (int v = 0; v < kTinyHeight; ++v)
    for (int u = 0; u < kTinyWidth; ++u)
      grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(30 * k + 7 * v + u + shift);
  return grey;
}

void write_cloud(const fs::path& file, int k) {
  pcl::PointCloud<pcl::PointXYZI> cloud(kTinyCloudWidth, kTinyCloudHeight);
  for (int row = 0; row < kTinyCloudHeight; ++row) {
    for (int col = 0; col < kTinyCloudWidth; ++col) {
      pcl::PointXYZI& p = cloud.at(col, row);
      p.x = 2.0f + 0.125f * static_cast<float>(k);
      p.y = 0.1f * static_cast<float>(col) - 0.15f;
      p.z = 0.3f * static_cast<float>(row) + 1e-3f;
      p.intensity = static_cast<float>(10 * row + col + k);
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud.at(1, 2).x = cloud.at(1, 2).y = cloud.at(1, 2).z = nan;
  cloud.is_dense = false;
  if (pcl::io::savePCDFileBinary(file.string(), cloud) != 0)
    throw std::runtime_error("cannot write " + file.string());
}

// Copies `in` to `out` message by message; `edit` writes each message (changed or not) or
// drops it by writing nothing.
using Edit = std::function<void(const rosbag::MessageInstance&, rosbag::Bag&)>;

void rewrite(const fs::path& in, const fs::path& out, const Edit& edit) {
  rosbag::Bag source(in.string(), rosbag::bagmode::Read);
  rosbag::Bag target(out.string(), rosbag::bagmode::Write);
  rosbag::View view(source);
  for (const rosbag::MessageInstance& message : view) edit(message, target);
}

void copy(const rosbag::MessageInstance& message, rosbag::Bag& target) {
  target.write(message.getTopic(), message.getTime(), message, message.getConnectionHeader());
}

template <class Message>
void write_changed(const rosbag::MessageInstance& original, const Message& changed,
                   rosbag::Bag& target) {
  target.write(original.getTopic(), original.getTime(), changed, original.getConnectionHeader());
}

fs::path in_folder(const fs::path& folder, const char* name) {
  fs::create_directories(folder);
  return folder / name;
}

}  // namespace

TempFolder::TempFolder() {
  std::string pattern = (fs::temp_directory_path() / "lintel_ros_test_XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed for " + pattern);
  path_ = pattern;
}

TempFolder::~TempFolder() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

fs::path write_tiny_dataset(const fs::path& folder, double depth_scale) {
  for (const char* sub : {"cloud", "depth", "color", "left", "right"})
    fs::create_directories(folder / sub);
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "format: lintel-dataset\n"
          "version: 1\n"
          "description: tiny dataset of the ROS 1 adapter tests\n"
          "sensors:\n"
          "  cloud:\n"
          "    frame: laser\n"
          "    T_base_sensor: {xyz: [0.25, 0, 1.2], rpy_deg: [0, 2.5, 0]}\n"
          "  depth:\n"
          "    frame: camera_depth_optical\n"
          "    T_base_sensor: {xyz: [0.1, 0.02, 1.0], rpy_deg: [-95, 0, -90]}\n"
          "    intrinsics: {fx: 7.5, fy: 7.25, cx: 3.5, cy: 2.5, width: 8, height: 6}\n"
          "    depth_scale: "
       << depth_scale
       << "\n"
          "  color:\n"
          "    frame: camera_color_optical\n"
          "    T_base_sensor: {xyz: [0.1, -0.025, 1.0], rpy_deg: [-90, 0, -90]}\n"
          "    intrinsics: {fx: 6.5, fy: 6.75, cx: 3.25, cy: 2.75, width: 8, height: 6}\n"
          "    distortion: [0.1, -0.2, 0.001, -0.002, 0.05]\n"
          "  left:\n"
          "    frame: left_optical\n"
          "    T_base_sensor: {xyz: [0, 0.06, 1.1], rpy_deg: [-90, 0, -90]}\n"
          "    intrinsics: {fx: 5, fy: 5, cx: 3.5, cy: 2.5, width: 8, height: 6}\n"
          "    baseline_m: 0.12\n"
          "  right:\n"
          "    frame: right_optical\n"
          "    T_base_sensor: {xyz: [0, -0.06, 1.1], rpy_deg: [-90, 0, -90]}\n"
          "    intrinsics: {fx: 5, fy: 5, cx: 3.5, cy: 2.5, width: 8, height: 6}\n"
          "    baseline_m: 0.12\n";
  write_text(folder / "sensor.yaml", yaml.str());

  std::ostringstream csv;
  csv.precision(17);
  csv << "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";
  for (int k = 0; k < kTinyFrames; ++k) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", k);
    const std::string stem = name;
    write_cloud(folder / "cloud" / (stem + ".pcd"), k);
    write_png(folder / "depth" / (stem + ".png"), depth_image(k));
    write_png(folder / "color" / (stem + ".png"), color_image(k));
    write_png(folder / "left" / (stem + ".png"), grey_image(k, 0));
    write_png(folder / "right" / (stem + ".png"), grey_image(k, 3));
    // Odometry: driving forward while turning left, yaw 0.05 rad per frame.
    const double yaw = 0.05 * k;
    csv << k << "," << 0.1 * k << ",cloud/" << stem << ".pcd,depth/" << stem << ".png,color/"
        << stem << ".png,left/" << stem << ".png,right/" << stem << ".png," << 0.3 * k << ","
        << 0.01 * k * k << ",0,0,0," << std::sin(yaw / 2) << "," << std::cos(yaw / 2) << "\n";
  }
  write_text(folder / "frames.csv", csv.str());
  return folder;
}

fs::path good_bag(const fs::path& folder) {
  const fs::path dataset = write_tiny_dataset(folder / "dataset");
  const fs::path bag = in_folder(folder, "good.bag");
  write_dataset_bag(dataset, bag);
  return bag;
}

fs::path bag_without_camera_info(const fs::path& folder) {
  const fs::path bag = in_folder(folder, "without_camera_info.bag");
  rewrite(good_bag(folder), bag, [](const rosbag::MessageInstance& message, rosbag::Bag& out) {
    if (message.getDataType() != "sensor_msgs/CameraInfo") copy(message, out);
  });
  return bag;
}

fs::path bag_with_unknown_depth_encoding(const fs::path& folder) {
  const std::string depth_topic = default_topics().depth;
  const fs::path bag = in_folder(folder, "unknown_depth_encoding.bag");
  rewrite(good_bag(folder), bag, [&](const rosbag::MessageInstance& message, rosbag::Bag& out) {
    if (message.getTopic() != depth_topic) return copy(message, out);
    sensor_msgs::Image image = *message.instantiate<sensor_msgs::Image>();
    image.encoding = "yuv422";  // 2 bytes per pixel like 16UC1: step and data stay right
    write_changed(message, image, out);
  });
  return bag;
}

fs::path bag_without_tf_static(const fs::path& folder) {
  const fs::path bag = in_folder(folder, "without_tf_static.bag");
  rewrite(good_bag(folder), bag, [](const rosbag::MessageInstance& message, rosbag::Bag& out) {
    if (message.getTopic() != "/tf_static") copy(message, out);
  });
  return bag;
}

fs::path bag_with_stamp_going_back(const fs::path& folder, const std::string& topic) {
  const std::string primary = topic.empty() ? default_topics().cloud : topic;
  const fs::path bag = in_folder(folder, "stamp_going_back.bag");
  int seen = 0;
  ros::Time first;
  rewrite(good_bag(folder), bag, [&](const rosbag::MessageInstance& message, rosbag::Bag& out) {
    if (message.getTopic() != primary) return copy(message, out);
    const int index = seen++;
    // Every message type here has a std_msgs/Header first; the types lintel writes per frame
    // are these two.
    if (message.getDataType() == "sensor_msgs/PointCloud2") {
      sensor_msgs::PointCloud2 cloud = *message.instantiate<sensor_msgs::PointCloud2>();
      if (index == 0) first = cloud.header.stamp;
      if (index == 2) cloud.header.stamp = first - ros::Duration(0.05);
      return write_changed(message, cloud, out);
    }
    if (message.getDataType() == "sensor_msgs/Image") {
      sensor_msgs::Image image = *message.instantiate<sensor_msgs::Image>();
      if (index == 0) first = image.header.stamp;
      if (index == 2) image.header.stamp = first - ros::Duration(0.05);
      return write_changed(message, image, out);
    }
    std::string what = "bag_with_stamp_going_back: ";
    what += primary;
    what += " is neither PointCloud2 nor Image";
    throw std::runtime_error(what);
  });
  if (seen < 3) throw std::runtime_error("bag_with_stamp_going_back: fewer than 3 messages");
  return bag;
}

fs::path truncated_bag(const fs::path& folder) {
  const fs::path bag = in_folder(folder, "truncated.bag");
  fs::copy_file(good_bag(folder), bag, fs::copy_options::overwrite_existing);
  fs::resize_file(bag, fs::file_size(bag) * 6 / 10);
  return bag;
}

fs::path bag_cloud_without_xyz(const fs::path& folder) {
  const fs::path bag = in_folder(folder, "cloud_without_xyz.bag");
  rewrite(good_bag(folder), bag, [](const rosbag::MessageInstance& message, rosbag::Bag& out) {
    if (message.getDataType() != "sensor_msgs/PointCloud2") return copy(message, out);
    sensor_msgs::PointCloud2 cloud = *message.instantiate<sensor_msgs::PointCloud2>();
    auto& fields = cloud.fields;
    fields.erase(std::remove_if(fields.begin(), fields.end(),
                                [](const sensor_msgs::PointField& field) {
                                  return field.name == "x" || field.name == "y" ||
                                         field.name == "z";
                                }),
                 fields.end());
    write_changed(message, cloud, out);
  });
  return bag;
}

}  // namespace lintel::ros1::testing
