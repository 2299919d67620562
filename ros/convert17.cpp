// ROS 1 messages -> lintel types (ros/convert17.hpp). C++17: includes ROS headers.
#include "ros/convert17.hpp"

#include <cv_bridge/cv_bridge.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl_conversions/pcl_conversions.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2/exceptions.h>

#include <iomanip>
#include <sstream>

#include "nodes/io/pcd_load.hpp"

namespace lintel::ros1 {

graph::Packet cloud_from_msg(const sensor_msgs::PointCloud2& msg, const std::string& point_type,
                             const std::string& topic) {
  const std::size_t expected = static_cast<std::size_t>(msg.row_step) * msg.height;
  if (msg.data.size() < expected ||
      msg.row_step < static_cast<std::size_t>(msg.point_step) * msg.width) {
    std::ostringstream text;
    text << topic << ": PointCloud2 holds " << msg.data.size() << " bytes, fewer than its "
         << msg.width << " x " << msg.height << " points need";
    throw RosError(text.str());
  }
  pcl::PCLPointCloud2 blob;
  pcl_conversions::toPCL(msg, blob);
  std::string type = point_type;
  if (type == "auto") {  // the richest type the fields allow (lintel convert bag)
    const auto has = [&msg](const char* name) {
      for (const auto& f : msg.fields)
        if (f.name == name) return true;
      return false;
    };
    type = has("intensity") ? "xyzi" : (has("rgb") || has("rgba")) ? "xyzrgb" : "xyz";
  }
  try {
    return io::cloud_from_blob(std::move(blob), io::parse_point_type(type),
                               {topic, "PointCloud2", "message"});
  } catch (const graph::NodeError& e) {
    throw RosError(e.what());
  }
}

cv::Mat color_from_msg(const sensor_msgs::Image& msg, const std::string& topic) {
  if (is_depth_encoding(msg.encoding) && msg.encoding != sensor_msgs::image_encodings::MONO16) {
    throw RosError(topic + ": encoding '" + msg.encoding +
                   "' is a depth encoding; a colour topic was expected");
  }
  try {
    return cv_bridge::toCvCopy(msg, sensor_msgs::image_encodings::BGR8)->image;
  } catch (const std::exception& e) {
    throw RosError(topic + ": cannot convert an image with encoding '" + msg.encoding +
                   "' to BGR (" + e.what() + ")");
  }
}

cv::Mat depth_from_msg(const sensor_msgs::Image& msg, const std::string& topic, double* scale) {
  namespace enc = sensor_msgs::image_encodings;
  if (msg.encoding != enc::TYPE_16UC1 && msg.encoding != enc::MONO16 &&
      msg.encoding != enc::TYPE_32FC1) {
    throw RosError(topic + ": depth encoding '" + msg.encoding +
                   "' is not supported (16UC1 millimetres or 32FC1 metres)");
  }
  cv::Mat depth;
  try {
    depth = cv_bridge::toCvCopy(msg, msg.encoding)->image;
  } catch (const std::exception& e) {
    throw RosError(topic + ": corrupt depth image (" + e.what() + ")");
  }
  *scale = depth.type() == CV_32FC1 ? 1.0 : 0.001;
  return depth;
}

Camera camera_from_info(const sensor_msgs::CameraInfo& info, bool rectified,
                        const std::string& topic) {
  Camera camera;
  if (rectified) {
    camera.fx = info.P[0];
    camera.fy = info.P[5];
    camera.cx = info.P[2];
    camera.cy = info.P[6];
  } else {
    camera.fx = info.K[0];
    camera.fy = info.K[4];
    camera.cx = info.K[2];
    camera.cy = info.K[5];
    camera.distortion.assign(info.D.begin(), info.D.end());
  }
  camera.width = static_cast<int>(info.width);
  camera.height = static_cast<int>(info.height);
  camera.known = true;
  if (!(camera.fx > 0) || !(camera.fy > 0) || camera.width <= 0 || camera.height <= 0) {
    std::ostringstream text;
    text << topic << ": CameraInfo needs fx, fy > 0 and a positive image size (fx " << camera.fx
         << ", fy " << camera.fy << ", " << camera.width << " x " << camera.height << ")";
    throw RosError(text.str());
  }
  return camera;
}

Eigen::Isometry3d to_eigen(const geometry_msgs::Transform& transform) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(transform.rotation.w, transform.rotation.x, transform.rotation.y,
                                  transform.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() =
      Eigen::Vector3d(transform.translation.x, transform.translation.y, transform.translation.z);
  return T;
}

Eigen::Isometry3d to_eigen(const geometry_msgs::Pose& pose) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                                  pose.orientation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return T;
}

Eigen::Isometry3d lookup(const tf2::BufferCore& tf, const std::string& target,
                         const std::string& source, const ros::Time& stamp) {
  if (target == source) return Eigen::Isometry3d::Identity();
  try {
    return to_eigen(tf.lookupTransform(target, source, stamp).transform);
  } catch (const tf2::TransformException& e) {
    std::ostringstream text;
    text.precision(15);
    text << "no tf transform " << target << " <- " << source << " at t = " << stamp.toSec() << " ("
         << e.what() << ")";
    std::string frames = tf.allFramesAsString();
    if (frames.empty()) frames = "none\n";
    text << "; tf frames in the input: " << frames.substr(0, frames.size() - 1);
    throw RosError(text.str());
  }
}

std::string sibling_info_topic(const std::string& image_topic) {
  const std::size_t slash = image_topic.rfind('/');
  if (slash == std::string::npos) return "camera_info";
  return image_topic.substr(0, slash + 1) + "camera_info";
}

bool is_depth_encoding(const std::string& encoding) {
  namespace enc = sensor_msgs::image_encodings;
  return encoding == enc::TYPE_16UC1 || encoding == enc::MONO16 || encoding == enc::TYPE_32FC1;
}

std::string stamp_text(const ros::Time& stamp) {
  std::ostringstream text;
  text << stamp.sec << '.' << std::setw(9) << std::setfill('0') << stamp.nsec;
  return text.str();
}

namespace {

Camera posed_camera(const sensor_msgs::CameraInfo* info, const std::string& info_topic,
                    const sensor_msgs::Image& image, const cv::Mat& mat, bool rectified,
                    const tf2::BufferCore& tf, const Topics& topics) {
  if (info == nullptr) throw RosError(info_topic + ": no CameraInfo message");
  Camera c = camera_from_info(*info, rectified, info_topic);
  if (c.width != mat.cols || c.height != mat.rows) {
    std::ostringstream text;
    text << "the image at t = " << stamp_text(image.header.stamp) << " is " << mat.cols << " x "
         << mat.rows << " but " << info_topic << " says " << c.width << " x " << c.height;
    throw RosError(text.str());
  }
  c.T_base_camera = lookup(tf, topics.base_frame, image.header.frame_id, image.header.stamp);
  return c;
}

}  // namespace

void assemble(Family family, const FrameMessages& m, const tf2::BufferCore& tf,
              const Topics& topics, const std::string& point_type, RosFrame& f) {
  switch (family) {
    case Family::Cloud:
      f.cloud = cloud_from_msg(*m.cloud, point_type, m.primary_topic);
      f.T_base_sensor =
          lookup(tf, topics.base_frame, m.cloud->header.frame_id, m.cloud->header.stamp);
      return;
    case Family::Rgbd:
      f.color = color_from_msg(*m.primary, m.primary_topic);
      f.depth = depth_from_msg(*m.partner, m.partner_topic, &f.depth_scale);
      f.color_camera = posed_camera(m.primary_info, m.primary_info_topic, *m.primary, f.color,
                                    false, tf, topics);
      f.depth_camera = posed_camera(m.partner_info, m.partner_info_topic, *m.partner, f.depth,
                                    false, tf, topics);
      return;
    case Family::Image:
      f.color = color_from_msg(*m.primary, m.primary_topic);
      if (m.primary_info != nullptr) {
        f.color_camera = posed_camera(m.primary_info, m.primary_info_topic, *m.primary, f.color,
                                      false, tf, topics);
      } else {  // no CameraInfo: a bare image, as io.image_source gives a photo
        f.color_camera.width = f.color.cols;
        f.color_camera.height = f.color.rows;
      }
      return;
    case Family::Stereo: {
      f.left = color_from_msg(*m.primary, m.primary_topic);
      f.right = color_from_msg(*m.partner, m.partner_topic);
      f.left_camera =
          posed_camera(m.primary_info, m.primary_info_topic, *m.primary, f.left, true, tf, topics);
      if (m.partner_info == nullptr)
        throw RosError(m.partner_info_topic + ": no CameraInfo message");
      const auto& P = m.partner_info->P;
      if (!(P[0] > 0) || !(-P[3] / P[0] > 0))
        throw RosError(
            m.partner_info_topic +
            ": the right camera's projection P gives no positive baseline (-P[3] / P[0])");
      f.baseline_m = -P[3] / P[0];
      if (f.right.size() != f.left.size())
        throw RosError("the left and right images at t = " + stamp_text(m.primary->header.stamp) +
                       " differ in size");
      return;
    }
  }
}

}  // namespace lintel::ros1
