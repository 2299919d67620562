// A lintel dataset folder written as a ROS 1 bag (ros/bag_writer.hpp has the topics, types and
// stamp convention). C++17: this file includes Debian's ROS 1 headers (shared/ros1.md).
#include "ros/bag_writer.hpp"

#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl_conversions/pcl_conversions.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <cv_bridge/cv_bridge.h>
#include <algorithm>
#include <boost/make_shared.hpp>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <system_error>
#include <utility>
#include <vector>

#include "graph/node.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"
#include "nodes/io/pcd_load.hpp"

namespace lintel::ros1 {
namespace {

namespace fs = std::filesystem;

// Where a message comes from, for error messages: "<dataset>/frames.csv:5 (frame 3)".
std::string where(const io::Dataset& dataset, const io::DatasetFrame& frame) {
  std::ostringstream out;
  out << (dataset.root / "frames.csv").string() << ":" << frame.csv_line << " (frame "
      << frame.frame << ")";
  return out.str();
}

[[noreturn]] void fail(const io::Dataset& dataset, const io::DatasetFrame& frame,
                       const fs::path& file, const std::string& what) {
  std::ostringstream out;
  out << file.string() << ": " << what << " (" << where(dataset, frame) << ")";
  throw RosError(out.str());
}

// header.stamp = offset + t, summed in whole seconds and nanoseconds apart: 1.7e9 + t as one
// double keeps only ~0.2 us of t.
ros::Time stamp_of(double offset_s, double t) {
  const double offset_whole = std::floor(offset_s), t_whole = std::floor(t);
  double fraction = (offset_s - offset_whole) + (t - t_whole);
  long long seconds = static_cast<long long>(offset_whole) + static_cast<long long>(t_whole);
  long long nanoseconds = std::llround(fraction * 1e9);
  seconds += nanoseconds / 1000000000LL;
  nanoseconds %= 1000000000LL;
  if (seconds < 0 || seconds > 0xffffffffLL) {
    std::ostringstream out;
    out << "stamp " << offset_s << " + " << t << " s is outside ROS 1 time (0 .. 2^32 s)";
    throw RosError(out.str());
  }
  return ros::Time(static_cast<std::uint32_t>(seconds), static_cast<std::uint32_t>(nanoseconds));
}

std::string frame_id_of(const io::SensorInfo& sensor) {
  if (!sensor.frame.empty()) return sensor.frame;
  if (sensor.name == "cloud") return "laser";
  std::string id = sensor.name;
  id += "_optical_frame";
  return id;
}

geometry_msgs::Transform transform_of(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform out;
  out.translation.x = T.translation().x();
  out.translation.y = T.translation().y();
  out.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.rotation());
  out.rotation.x = q.x();
  out.rotation.y = q.y();
  out.rotation.z = q.z();
  out.rotation.w = q.w();
  return out;
}

// The point type the PCD's fields give: rgb/rgba -> XYZRGB, intensity -> XYZI, else XYZ.
io::PointType point_type_of(const fs::path& file, const io::Dataset& dataset,
                            const io::DatasetFrame& frame) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_index = 0;
  if (pcl::PCDReader().readHeader(file.string(), header, origin, orientation, version, data_type,
                                  data_index) != 0)
    fail(dataset, frame, file, "cannot read the PCD header");
  bool rgb = false, intensity = false;
  for (const auto& field : header.fields) {
    rgb = rgb || field.name == "rgb" || field.name == "rgba";
    intensity = intensity || field.name == "intensity";
  }
  return rgb ? io::PointType::XYZRGB : intensity ? io::PointType::XYZI : io::PointType::XYZ;
}

template <class Cloud>
sensor_msgs::PointCloud2 cloud_message(const graph::Packet& packet) {
  sensor_msgs::PointCloud2 message;
  pcl::toROSMsg(*std::static_pointer_cast<const Cloud>(packet.data), message);
  return message;
}

sensor_msgs::PointCloud2 read_cloud(const io::Dataset& dataset, const io::DatasetFrame& frame,
                                    const fs::path& file) {
  const io::PointType type = point_type_of(file, dataset, frame);
  graph::Packet packet;
  try {
    packet = io::load_pcd(file, type);
  } catch (const std::exception& e) {  // load_pcd's message starts with the file
    std::ostringstream out;
    out << e.what() << " (" << where(dataset, frame) << ")";
    throw RosError(out.str());
  }
  switch (type) {
    case io::PointType::XYZRGB:
      return cloud_message<CloudXYZRGB>(packet);
    case io::PointType::XYZI:
      return cloud_message<CloudXYZI>(packet);
    case io::PointType::XYZ:
      break;
  }
  return cloud_message<CloudXYZ>(packet);
}

cv::Mat read_image(const io::Dataset& dataset, const io::DatasetFrame& frame,
                   const fs::path& file) {
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) fail(dataset, frame, file, "cannot read the image");
  return image;
}

// A colour or stereo image as bgr8 (mono8 when grey; the alpha of a BGRA PNG is dropped).
sensor_msgs::Image colour_message(const io::Dataset& dataset, const io::DatasetFrame& frame,
                                  const fs::path& file, const std_msgs::Header& header) {
  cv::Mat image = read_image(dataset, frame, file);
  if (image.depth() != CV_8U) fail(dataset, frame, file, "not an 8-bit image");
  std::string encoding;
  if (image.channels() == 1) {
    encoding = "mono8";
  } else if (image.channels() == 3) {
    encoding = "bgr8";
  } else if (image.channels() == 4) {
    cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
    encoding = "bgr8";
  } else {
    fail(dataset, frame, file, "an image with 2 channels (expected grey, BGR or BGRA)");
  }
  sensor_msgs::Image message;
  cv_bridge::CvImage(header, encoding, image).toImageMsg(message);
  return message;
}

// 16UC1 millimetres when depth_scale is 0.001 (the PNG as it is), otherwise 32FC1 metres with
// NaN where the PNG has 0 (no return; REP 118).
sensor_msgs::Image depth_message(const io::Dataset& dataset, const io::DatasetFrame& frame,
                                 const fs::path& file, double depth_scale,
                                 const std_msgs::Header& header) {
  const cv::Mat image = read_image(dataset, frame, file);
  if (image.type() != CV_16UC1) fail(dataset, frame, file, "depth is not a 16-bit grey image");
  sensor_msgs::Image message;
  if (std::abs(depth_scale - 0.001) < 1e-12) {
    cv_bridge::CvImage(header, "16UC1", image).toImageMsg(message);
    return message;
  }
  cv::Mat metres;
  image.convertTo(metres, CV_32FC1, depth_scale);
  metres.setTo(std::numeric_limits<float>::quiet_NaN(), image == 0);
  cv_bridge::CvImage(header, "32FC1", metres).toImageMsg(message);
  return message;
}

// The ROS distortion model for OpenCV's coefficients: plumb_bob (k1 k2 p1 p2 k3; 4 are padded
// with k3 = 0, none gives zeros) or rational_polynomial (8). ROS 1 has no model for 12 or 14.
void set_distortion(const io::SensorInfo& sensor, const fs::path& sensor_yaml,
                    sensor_msgs::CameraInfo& info) {
  const std::vector<double>& d = sensor.distortion;
  if (d.size() <= 5) {
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);
    std::copy(d.begin(), d.end(), info.D.begin());
  } else if (d.size() == 8) {
    info.distortion_model = "rational_polynomial";
    info.D = d;
  } else {
    std::ostringstream out;
    out << sensor_yaml.string() << ": sensor " << sensor.name << " has " << d.size()
        << " distortion coefficients; a ROS 1 CameraInfo holds 4, 5 (plumb_bob) or 8 "
           "(rational_polynomial)";
    throw RosError(out.str());
  }
}

// K, R = I, P = [K | (Tx, 0, 0)], D; Tx = -fx * baseline for the right camera of a pair.
sensor_msgs::CameraInfo camera_info(const io::SensorInfo& sensor, const fs::path& sensor_yaml,
                                    double projection_tx) {
  const io::CameraIntrinsics& k = *sensor.intrinsics;
  sensor_msgs::CameraInfo info;
  info.width = static_cast<std::uint32_t>(k.width);
  info.height = static_cast<std::uint32_t>(k.height);
  set_distortion(sensor, sensor_yaml, info);
  info.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {k.fx, 0, k.cx, projection_tx, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  return info;
}

// The stereo baseline for the right camera's P[3]: baseline_m of right (or left), else the
// distance along the left camera's x from the poses, else 0 (no left camera).
double stereo_baseline(const io::Dataset& dataset) {
  const io::SensorInfo* right = dataset.find_sensor("right");
  const io::SensorInfo* left = dataset.find_sensor("left");
  if (right && right->baseline_m) return *right->baseline_m;
  if (left && left->baseline_m) return *left->baseline_m;
  if (right && left)
    return (left->T_base_sensor.inverse() * right->T_base_sensor).translation().x();
  return 0;
}

std::string or_default(const std::string& value, const std::string& fallback) {
  return value.empty() ? fallback : value;
}

// Topic names with the empty ones taken from default_topics().
Topics filled(const Topics& given) {
  const Topics d = default_topics();
  Topics t = given;
  t.cloud = or_default(t.cloud, d.cloud);
  t.color = or_default(t.color, d.color);
  t.color_info = or_default(t.color_info, d.color_info);
  t.depth = or_default(t.depth, d.depth);
  t.depth_info = or_default(t.depth_info, d.depth_info);
  t.left = or_default(t.left, d.left);
  t.left_info = or_default(t.left_info, d.left_info);
  t.right = or_default(t.right, d.right);
  t.right_info = or_default(t.right_info, d.right_info);
  t.odom = or_default(t.odom, d.odom);
  t.base_frame = or_default(t.base_frame, d.base_frame);
  t.world_frame = or_default(t.world_frame, d.world_frame);
  return t;
}

class Writer {
 public:
  Writer(const io::Dataset& dataset, const fs::path& bag_path, const BagWriteOptions& options)
      : dataset_(dataset),
        topics_(filled(options.topics)),
        offset_(options.stamp_offset_s),
        sensor_yaml_(dataset.root / "sensor.yaml") {
    try {
      bag_.open(bag_path.string(), rosbag::bagmode::Write);
      bag_.setCompression(options.lz4 ? rosbag::compression::LZ4
                                      : rosbag::compression::Uncompressed);
    } catch (const rosbag::BagException& e) {
      std::ostringstream out;
      out << bag_path.string() << ": cannot write the bag: " << e.what();
      throw RosError(out.str());
    }
  }

  void write_all() {
    for (const io::DatasetFrame& frame : dataset_.frames) {
      const ros::Time stamp = stamp_of(offset_, frame.t);
      if (summary_.frames == 0) write_tf_static(stamp);
      write_frame(frame, stamp);
      ++summary_.frames;
    }
  }

  BagWriteSummary close() {
    bag_.close();
    return summary_;
  }

 private:
  template <class Message>
  void write(const std::string& topic, const ros::Time& stamp, const Message& message,
             bool latched = false) {
    if (latched) {
      // rosbag play re-publishes a latched connection as latched (what rosbag record keeps
      // from a /tf_static publisher). A connection header given to Bag::write is stored as it
      // is, so it must carry the type fields rosbag fills in otherwise (Python's rosbag
      // refuses a bag without them).
      auto header = boost::make_shared<ros::M_string>();
      (*header)["type"] = ros::message_traits::datatype(message);
      (*header)["md5sum"] = ros::message_traits::md5sum(message);
      (*header)["message_definition"] = ros::message_traits::definition(message);
      (*header)["callerid"] = "/lintel_bag_writer";
      (*header)["latching"] = "1";
      bag_.write(topic, stamp, message, header);
    } else {
      bag_.write(topic, stamp, message);
    }
    ++summary_.messages[topic];
  }

  std_msgs::Header header_of(const io::SensorInfo& sensor, const ros::Time& stamp) {
    std_msgs::Header header;
    header.stamp = stamp;
    header.frame_id = frame_id_of(sensor);
    header.seq = static_cast<std::uint32_t>(summary_.frames);
    return header;
  }

  // base_frame -> each sensor frame; sensors sharing a frame name must share the pose.
  void write_tf_static(const ros::Time& stamp) {
    tf2_msgs::TFMessage message;
    std::map<std::string, const io::SensorInfo*> by_frame;
    for (const auto& [name, sensor] : dataset_.sensors) {
      const std::string child = frame_id_of(sensor);
      const auto [it, added] = by_frame.emplace(child, &sensor);
      if (!added) {
        if (!it->second->T_base_sensor.isApprox(sensor.T_base_sensor, 1e-9)) {
          std::ostringstream out;
          out << sensor_yaml_.string() << ": sensors " << it->second->name << " and " << name
              << " share the frame '" << child << "' but not T_base_sensor";
          throw RosError(out.str());
        }
        continue;
      }
      geometry_msgs::TransformStamped transform;
      transform.header.stamp = stamp;
      transform.header.frame_id = topics_.base_frame;
      transform.child_frame_id = child;
      transform.transform = transform_of(sensor.T_base_sensor);
      message.transforms.push_back(transform);
    }
    write("/tf_static", stamp, message, true);
  }

  void write_frame(const io::DatasetFrame& frame, const ros::Time& stamp) {
    for (const char* name : io::kDatasetSensors) {
      const std::string& file = frame.file(name);
      if (file.empty()) continue;
      const io::SensorInfo* sensor = dataset_.find_sensor(name);
      if (!sensor) fail(dataset_, frame, dataset_.root / file, "sensor not in sensor.yaml");
      write_sensor(frame, *sensor, dataset_.root / file, stamp);
    }
    if (frame.T_world_base) write_odometry(*frame.T_world_base, stamp);
  }

  void write_sensor(const io::DatasetFrame& frame, const io::SensorInfo& sensor,
                    const fs::path& file, const ros::Time& stamp) {
    const std_msgs::Header header = header_of(sensor, stamp);
    const std::string& name = sensor.name;
    if (name == "cloud") {
      sensor_msgs::PointCloud2 cloud = read_cloud(dataset_, frame, file);
      cloud.header = header;
      write(topics_.cloud, stamp, cloud);
      return;
    }
    if (!sensor.intrinsics) fail(dataset_, frame, file, "the camera has no intrinsics");
    sensor_msgs::CameraInfo info =
        camera_info(sensor, sensor_yaml_,
                    name == "right" ? -sensor.intrinsics->fx * stereo_baseline(dataset_) : 0.0);
    info.header = header;
    if (name == "depth") {
      write(topics_.depth, stamp,
            depth_message(dataset_, frame, file, sensor.depth_scale.value_or(0.001), header));
      write(topics_.depth_info, stamp, info);
    } else if (name == "color") {
      write(topics_.color, stamp, colour_message(dataset_, frame, file, header));
      write(topics_.color_info, stamp, info);
    } else if (name == "left") {
      write(topics_.left, stamp, colour_message(dataset_, frame, file, header));
      write(topics_.left_info, stamp, info);
    } else if (name == "right") {
      write(topics_.right, stamp, colour_message(dataset_, frame, file, header));
      write(topics_.right_info, stamp, info);
    }
  }

  // nav_msgs/Odometry world_frame -> base_frame (pose only: the dataset has no velocities or
  // covariances, so twist and both covariances stay 0) and the same transform on /tf.
  void write_odometry(const Eigen::Isometry3d& T_world_base, const ros::Time& stamp) {
    const geometry_msgs::Transform transform = transform_of(T_world_base);
    nav_msgs::Odometry odometry;
    odometry.header.stamp = stamp;
    odometry.header.frame_id = topics_.world_frame;
    odometry.header.seq = static_cast<std::uint32_t>(summary_.frames);
    odometry.child_frame_id = topics_.base_frame;
    odometry.pose.pose.position.x = transform.translation.x;
    odometry.pose.pose.position.y = transform.translation.y;
    odometry.pose.pose.position.z = transform.translation.z;
    odometry.pose.pose.orientation = transform.rotation;
    write(topics_.odom, stamp, odometry);

    tf2_msgs::TFMessage tf;
    geometry_msgs::TransformStamped stamped;
    stamped.header = odometry.header;
    stamped.child_frame_id = topics_.base_frame;
    stamped.transform = transform;
    tf.transforms.push_back(stamped);
    write("/tf", stamp, tf);
  }

  const io::Dataset& dataset_;
  const Topics topics_;
  const double offset_;
  const fs::path sensor_yaml_;
  rosbag::Bag bag_;
  BagWriteSummary summary_;
};

}  // namespace

std::string BagWriteSummary::text() const {
  std::ostringstream out;
  out << frames << " frames:";
  bool first = true;
  for (const auto& [topic, count] : messages) {
    out << (first ? " " : ", ") << topic << " " << count;
    first = false;
  }
  return out.str();
}

BagWriteSummary write_dataset_bag(const fs::path& dataset_folder, const fs::path& bag,
                                  const BagWriteOptions& options) {
  io::Dataset dataset;
  try {
    dataset = io::read_dataset(dataset_folder);
  } catch (const io::DatasetError& e) {
    throw RosError(e.what());
  }
  if (dataset.frames.empty()) {
    std::ostringstream out;
    out << (dataset_folder / "frames.csv").string() << ": no frames to write";
    throw RosError(out.str());
  }
  if (bag.has_parent_path()) {
    std::error_code ignored;
    fs::create_directories(bag.parent_path(), ignored);
  }
  // Written under another name and renamed when complete, so a failed write never leaves a
  // truncated bag under the name asked for.
  fs::path partial = bag;
  partial += ".part";
  try {
    Writer writer(dataset, partial, options);
    writer.write_all();
    BagWriteSummary summary = writer.close();
    fs::rename(partial, bag);
    return summary;
  } catch (const rosbag::BagException& e) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    std::ostringstream out;
    out << bag.string() << ": cannot write the bag: " << e.what();
    throw RosError(out.str());
  } catch (...) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw;
  }
}

}  // namespace lintel::ros1
