// ROS 1 messages -> lintel types, shared by the bag reader (bag_frames.cpp) and the live
// subscriber (live_frames.cpp). C++17 only: it includes ROS message headers (ros/frames.hpp
// says why). Every function throws RosError naming the topic and what is wrong.
#pragma once

#include <geometry_msgs/Transform.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/buffer_core.h>

#include <string>
#include <vector>

#include "ros/frames.hpp"

namespace lintel::ros1 {

// The points of a PointCloud2 as the CloudXYZ / CloudXYZI / CloudXYZRGB `point_type` names (the
// fields it needs must be there: x y z; intensity; rgb or rgba; "auto": XYZI when the message
// has intensity, else XYZRGB when it has rgb/rgba, else XYZ). Organised clouds keep their
// width x height.
graph::Packet cloud_from_msg(const sensor_msgs::PointCloud2& msg, const std::string& point_type,
                             const std::string& topic);

// A colour or mono image as 8-bit BGR (bgr8, rgb8, bgra8, rgba8, mono8, mono16 and the Bayer
// encodings cv_bridge converts).
cv::Mat color_from_msg(const sensor_msgs::Image& msg, const std::string& topic);

// A depth image as stored: 16UC1 (= mono16, millimetres; *scale = 0.001) or 32FC1 metres
// (*scale = 1). Other encodings are refused.
cv::Mat depth_from_msg(const sensor_msgs::Image& msg, const std::string& topic, double* scale);

// Intrinsics from K (or from P when `rectified`: a rectified stereo pair's new camera matrix),
// image size, distortion D. T_base_camera is left for the caller (tf).
Camera camera_from_info(const sensor_msgs::CameraInfo& info, bool rectified,
                        const std::string& topic);

Eigen::Isometry3d to_eigen(const geometry_msgs::Transform& transform);
Eigen::Isometry3d to_eigen(const geometry_msgs::Pose& pose);

// tf's `target` <- `source` at `stamp`; identity when the frames are the same. Throws RosError
// naming both frames and the stamp (and the frames tf knows) when tf cannot give it.
Eigen::Isometry3d lookup(const tf2::BufferCore& tf, const std::string& target,
                         const std::string& source, const ros::Time& stamp);

// The sibling CameraInfo topic of an image topic: /a/b/image_raw -> /a/b/camera_info.
std::string sibling_info_topic(const std::string& image_topic);

// Whether an Image encoding is a depth encoding (16UC1, mono16, 32FC1).
bool is_depth_encoding(const std::string& encoding);

// The messages of one frame, as the bag reader or the live subscriber paired them. Which are
// set depends on the family: cloud (Cloud); primary = colour (Rgbd, Image) or left (Stereo);
// partner = depth (Rgbd) or right (Stereo); infos may be null for the Image family.
struct FrameMessages {
  sensor_msgs::PointCloud2::ConstPtr cloud;
  sensor_msgs::Image::ConstPtr primary, partner;
  const sensor_msgs::CameraInfo* primary_info = nullptr;
  const sensor_msgs::CameraInfo* partner_info = nullptr;
  std::string primary_topic, partner_topic, primary_info_topic, partner_info_topic;
};

// Converts one frame's messages into `out` (all but index, t, source and odometry), with the
// sensor poses from `tf` at the messages' stamps. Throws RosError naming topic and stamp.
void assemble(Family family, const FrameMessages& m, const tf2::BufferCore& tf,
              const Topics& topics, const std::string& point_type, RosFrame& out);

// "<sec>.<nsec>" with nine digits of nanoseconds.
std::string stamp_text(const ros::Time& stamp);

}  // namespace lintel::ros1
