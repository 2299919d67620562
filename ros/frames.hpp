// The boundary between lintel's ROS 1 adapter and the rest of lintel (docs/ros.md).
//
// Debian's ROS 1 message headers do not compile as C++20 (shared/ros1.md), so every file that
// includes a ROS header is compiled as C++17 (the target lintel_ros17) and this header, which
// both sides include, holds no ROS type: frames come out of a bag or a live subscription as
// lintel's own types (PCL clouds in a graph::Packet, cv::Mat images, lintel::Camera, Eigen poses).
//
// A frame is assembled around one message of the family's primary topic (the cloud; the colour
// image; the left image): the other image topics are paired with it by header stamp (the nearest
// within `max_dt_s`, approximate-time), CameraInfo is the latest one on its topic at or before the
// frame (the first one when none came before), the sensor pose is tf's base_frame <- the message's
// frame_id at the stamp, and odometry is the nav_msgs/Odometry message nearest in time (or tf's
// world_frame <- base_frame).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "graph/types.hpp"
#include "nodes/common/image_types.hpp"

namespace lintel::ros1 {

// A bag or subscription that cannot give frames (unreadable or truncated bag, a topic missing,
// an unsupported encoding): the message names the bag, topic and what is wrong.
class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Family { Cloud, Rgbd, Image, Stereo };

// Topic and frame names. An empty topic means "the one topic of the right message type" (in
// the bag, or on the master when live); with several candidates the error lists them and names
// the parameter that chooses.
struct Topics {
  std::string cloud;       // sensor_msgs/PointCloud2
  std::string color;       // sensor_msgs/Image, colour or mono encodings
  std::string color_info;  // sensor_msgs/CameraInfo; "" = the image topic's sibling camera_info
  std::string depth;       // sensor_msgs/Image, 16UC1 (mm) or 32FC1 (m)
  std::string depth_info;
  std::string left, left_info, right, right_info;  // rectified stereo pair
  std::string odom;  // nav_msgs/Odometry; "none" = odometry from tf or none
  std::string base_frame = "base_link";
  std::string world_frame;  // tf frame of odometry when there is no Odometry topic; "" = none
  double max_dt_s = 0.02;   // pairing tolerance between image topics and with odometry
};

// The names a bag written by lintel uses (`lintel sim --bag`, write_dataset_bag) and that the
// live node subscribes to unless told otherwise.
Topics default_topics();

// One assembled frame. Only the fields of the stream's family are filled.
struct RosFrame {
  std::int64_t index = 0;  // 0, 1, 2, ... in stamp order of the primary topic
  double t = 0;            // header stamp of the primary message, seconds
  std::string source;      // "<topic>@<stamp>"
  // Cloud family: a CloudXYZ / CloudXYZI / CloudXYZRGB packet, in the sensor frame.
  graph::Packet cloud;
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  // Rgbd and Image families: colour as 8-bit BGR; depth as CV_16UC1 (metres = value *
  // depth_scale) or CV_32FC1 metres, in its own camera (registration is the source's job).
  cv::Mat color, depth;
  double depth_scale = 1.0;
  Camera color_camera, depth_camera;  // intrinsics from CameraInfo, T_base_camera from tf
  // Stereo family: the rectified pair, the left camera and the baseline (from the right
  // CameraInfo's projection, -P[3] / P[0]).
  cv::Mat left, right;
  Camera left_camera;
  double baseline_m = 0;
  std::optional<Eigen::Isometry3d> T_world_base;
  // Not empty: the frame could not be assembled (no tf at its stamp, an unknown encoding, a
  // corrupt message); the source fails this frame with this message and goes on.
  std::string error;
};

// Counts for the closing summary: what was read and what could not be used.
struct StreamStats {
  std::size_t frames = 0;        // frames handed out (failed ones included)
  std::size_t failed = 0;        // of which carried an error
  std::size_t unpaired = 0;      // primary messages without a partner within max_dt_s
  std::size_t out_of_order = 0;  // messages whose stamp went back on their topic (skipped)
  std::size_t dropped_live = 0;  // live: frames dropped because the graph was busy
  std::string summary() const;   // one line, e.g. "120 frames, 2 unpaired, 0 out of order"
};

// Where a ros.* source gets its frames: a bag (BagFrames) or a live subscription (LiveFrames).
class FrameStream {
 public:
  virtual ~FrameStream() = default;
  // The next frame; nullopt at the end of the bag, or when a live node shuts down.
  virtual std::optional<RosFrame> next() = 0;
  virtual std::optional<std::size_t> size() const { return std::nullopt; }
  virtual const StreamStats& stats() const = 0;
  virtual const Topics& topics() const = 0;  // with the topics chosen filled in
};

// The frames of a bag, in stamp order. The constructor opens the bag and checks the topics
// (throws RosError); next() assembles one frame at a time.
class BagFrames final : public FrameStream {
 public:
  BagFrames(const std::string& bag_path, Family family, Topics topics, std::string point_type);
  ~BagFrames() override;
  BagFrames(const BagFrames&) = delete;
  BagFrames& operator=(const BagFrames&) = delete;

  std::optional<std::size_t> size() const override;  // messages on the primary topic
  std::optional<RosFrame> next() override;
  const StreamStats& stats() const override;
  const Topics& topics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Live frames from a running master (ros/live_frames.cpp): subscribes to the family's topics,
// /tf, /tf_static and the odometry topic, and pairs messages as they arrive. At most `queue`
// assembled frames wait for the graph; when input outpaces it the oldest is dropped and counted
// (StreamStats::dropped_live). next() blocks until a frame is ready or ROS shuts down.
struct LiveOptions {
  std::size_t queue = 2;
};
std::unique_ptr<FrameStream> open_live(Family family, Topics topics, std::string point_type,
                                       LiveOptions options);

// ros::init for the `lintel ros` command, then waits up to `master_timeout_s` for the master
// (ROS_MASTER_URI). Returns false with `error` set when there is none; starts the callback
// threads otherwise. shutdown_ros() stops them (on SIGINT, at the end).
// `remappings` are ROS's "from:=to" arguments (topic remaps, __name, __ns, __log as roslaunch
// passes them).
bool init_ros(const std::string& node_name, const std::vector<std::string>& remappings,
              double master_timeout_s, std::string* error);
void shutdown_ros();
bool ros_ok();

// The node's private parameter `name` (~name) as a list of strings: a list parameter, or one
// string; empty when it is not set. `lintel ros` reads ~set and ~var this way (docs/ros.md).
std::vector<std::string> private_param_strings(const std::string& name);

// Live sources end after this many frames in all (0: no limit; `lintel ros --max-frames`).
void set_live_frame_limit(std::int64_t frames);
// Makes every live source's next() return nullopt at once (SIGINT); async-signal-safe.
void request_live_stop();

// True for a path that names a ROS 1 bag (.bag).
bool is_bag_path(const std::string& path);

}  // namespace lintel::ros1
