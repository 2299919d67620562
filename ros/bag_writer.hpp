// Writes a lintel dataset folder (docs/formats.md, "Dataset folder") as a ROS 1 bag, with the
// topics and frames a bag reader (ros/frames.hpp, BagFrames) and ordinary ROS tools expect:
//
//   cloud        sensor_msgs/PointCloud2  the PCD's fields (XYZ, XYZI or XYZRGB), width x height
//   color        sensor_msgs/Image bgr8 (mono8 for a grey PNG) + sensor_msgs/CameraInfo
//   depth        sensor_msgs/Image 16UC1 (the PNG's millimetres) when depth_scale is 0.001,
//                otherwise 32FC1 metres (value * depth_scale) + CameraInfo
//   left, right  sensor_msgs/Image + CameraInfo; the right one's P[3] = -fx * baseline (ROS
//                stereo convention), the left one's P[3] = 0
//   /tf_static   tf2_msgs/TFMessage, once at the first stamp: base_frame -> every sensor frame
//                (T_base_sensor)
//   odom         nav_msgs/Odometry (frame_id world_frame, child base_frame) and /tf
//                world_frame -> base_frame, per frame, when frames.csv has odometry
//
// Stamps: header.stamp = stamp_offset_s + the frame's t. The default offset (1.7e9 s, November
// 2023) makes stamps look like a real recording's wall-clock time and keeps them away from 0,
// which ROS reads as "no stamp" (tf, message_filters). header.frame_id is the sensor's `frame`
// from sensor.yaml.
//
// No ROS type here: this header is included by C++20 code (apps/lintel) and compiled with the
// C++17 adapter (lintel_ros17).
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>

#include "ros/frames.hpp"

namespace lintel::ros1 {

struct BagWriteOptions {
  // Topic names; the empty ones fall back to default_topics(). base_frame and world_frame name
  // the tf frames of the robot base and of odometry ("" = default_topics()'s).
  Topics topics = default_topics();
  double stamp_offset_s = 1.7e9;  // s, added to every frame's t
  bool lz4 = true;                // LZ4-compress the bag's chunks
};

// What was written: messages per topic, for the command's summary and for tests.
struct BagWriteSummary {
  std::size_t frames = 0;
  std::map<std::string, std::size_t> messages;  // topic -> message count
  std::string text() const;                     // "12 frames: /points 12, /tf_static 1, ..."
};

// Reads `dataset` (strict reader, nodes/io/dataset.hpp) and writes `bag` (overwritten). Throws
// RosError naming the dataset file and frame for a file that cannot be read or converted
// (a dataset error keeps the reader's "file:line: what" message), or the bag for a write error.
BagWriteSummary write_dataset_bag(const std::filesystem::path& dataset,
                                  const std::filesystem::path& bag,
                                  const BagWriteOptions& options = {});

}  // namespace lintel::ros1
