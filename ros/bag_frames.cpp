// The frames of a ROS 1 bag (ros/frames.hpp; docs/ros.md "Bags as input"). C++17: includes
// rosbag and message headers.
//
// Opening reads the bag's index, picks the topics (given, or the one topic of the right type),
// loads tf (/tf and /tf_static) and odometry whole, and lists the header stamps of the primary
// and partner image topics. Messages whose stamp goes back on their topic are skipped and
// counted. next() then decodes one frame at a time, so memory stays at one frame however long the
// bag: the primary message, the partner nearest in stamp within max_dt_s (none: the primary is
// unpaired, counted and skipped), the latest CameraInfo at or before the stamp, the sensor pose
// from tf at the stamp, the odometry nearest in stamp within max_dt_s.
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "ros/convert17.hpp"
#include "ros/frames.hpp"

namespace lintel::ros1 {

Topics default_topics() {
  Topics t;
  t.cloud = "/points";
  t.color = "/camera/color/image_raw";
  t.color_info = "/camera/color/camera_info";
  t.depth = "/camera/depth/image_raw";
  t.depth_info = "/camera/depth/camera_info";
  t.left = "/stereo/left/image_rect";
  t.left_info = "/stereo/left/camera_info";
  t.right = "/stereo/right/image_rect";
  t.right_info = "/stereo/right/camera_info";
  t.odom = "/odom";
  t.base_frame = "base_link";
  t.world_frame = "odom";
  return t;
}

std::string StreamStats::summary() const {
  std::ostringstream text;
  text << frames << " frames (" << failed << " failed), " << unpaired
       << " unpaired messages skipped, " << out_of_order << " out-of-order messages skipped";
  if (dropped_live > 0) text << ", " << dropped_live << " frames dropped while busy";
  return text.str();
}

bool is_bag_path(const std::string& path) {
  return std::filesystem::path(path).extension() == ".bag";
}

namespace {

constexpr const char* kImage = "sensor_msgs/Image";
constexpr const char* kCameraInfo = "sensor_msgs/CameraInfo";
constexpr const char* kPointCloud2 = "sensor_msgs/PointCloud2";
constexpr const char* kOdometry = "nav_msgs/Odometry";
constexpr const char* kTf = "tf2_msgs/TFMessage";

// Index of the stamp nearest to `t` within `max_dt` in increasing `stamps`, or -1.
long nearest(const std::vector<ros::Time>& stamps, const ros::Time& t, double max_dt) {
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), t);
  long best = -1;
  double best_dt = max_dt;
  for (auto c = it == stamps.begin() ? it : it - 1; c != stamps.end() && c <= it; ++c) {
    const double dt = std::abs((*c - t).toSec());
    if (dt <= best_dt) {
      best_dt = dt;
      best = static_cast<long>(c - stamps.begin());
    }
  }
  return best;
}

// The messages of one topic that are in stamp order (bag order, stamps strictly increasing).
struct StampedTopic {
  std::string topic;
  std::deque<rosbag::MessageInstance> messages;
  std::vector<ros::Time> stamps;
};

struct Infos {
  std::string topic;
  std::vector<ros::Time> stamps;
  std::vector<sensor_msgs::CameraInfo> infos;

  // The latest at or before `t`, else the first; nullptr when the topic had none.
  const sensor_msgs::CameraInfo* at(const ros::Time& t) const {
    if (infos.empty()) return nullptr;
    const auto it = std::upper_bound(stamps.begin(), stamps.end(), t);
    return it == stamps.begin() ? &infos.front()
                                : &infos[static_cast<std::size_t>(it - stamps.begin()) - 1];
  }
};

}  // namespace

struct BagFrames::Impl {
  std::string path;
  Family family;
  Topics topics;
  std::string point_type;
  rosbag::Bag bag;
  std::map<std::string, std::string> types;      // topic -> datatype
  std::map<std::string, std::string> encodings;  // Image topic -> its first message's encoding
  std::unique_ptr<tf2::BufferCore> tf;
  std::vector<ros::Time> odom_stamps;
  std::vector<Eigen::Isometry3d> odom_poses;
  bool world_from_tf = false;
  StampedTopic primary, partner;  // partner: depth (Rgbd) or right (Stereo)
  Infos primary_info, partner_info;
  std::size_t cursor = 0;
  StreamStats stats;

  std::string topic_list() const {
    std::ostringstream text;
    bool first = true;
    for (const auto& [topic, type] : types) {
      text << (first ? "" : ", ") << topic << " (" << type << ")";
      first = false;
    }
    return types.empty() ? std::string("none") : text.str();
  }

  [[noreturn]] void fail(const std::string& what) const { throw RosError(path + ": " + what); }

  // The first message's encoding of an Image topic ("" when it has none), read once per topic
  // (the colour and the depth choice both ask about every Image topic).
  std::string first_encoding(const std::string& topic) {
    const auto known = encodings.find(topic);
    if (known != encodings.end()) return known->second;
    std::string encoding;
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      if (const auto image = m.instantiate<sensor_msgs::Image>()) encoding = image->encoding;
      break;
    }
    encodings[topic] = encoding;
    return encoding;
  }

  // The topic to read: `given` (which must be in the bag with `type`), else the one topic of
  // `type` that `accept` takes.
  template <class Accept>
  std::string choose(const std::string& given, const std::string& type, const std::string& what,
                     const std::string& param, Accept accept) {
    if (!given.empty()) {
      const auto it = types.find(given);
      if (it == types.end())
        fail("no topic " + given + " (" + param + ") in the bag; topics: " + topic_list());
      if (it->second != type)
        fail(given + " holds " + it->second + ", not " + type + " (" + param + ")");
      return given;
    }
    std::vector<std::string> candidates;
    for (const auto& [topic, t] : types)
      if (t == type && accept(topic)) candidates.push_back(topic);
    if (candidates.size() == 1) return candidates.front();
    if (candidates.empty())
      fail("no " + what + " topic (" + type + ") in the bag; topics: " + topic_list());
    std::string list;
    for (const std::string& c : candidates) list += (list.empty() ? "" : ", ") + c;
    fail("several " + what + " topics (" + list + "): choose one with the parameter " + param);
  }

  void index_topic(StampedTopic& out, const std::string& topic) {
    out.topic = topic;
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    std::size_t skipped = 0;
    for (const rosbag::MessageInstance& m : view) {
      ros::Time stamp;
      if (const auto image = m.instantiate<sensor_msgs::Image>()) {
        stamp = image->header.stamp;
      } else if (const auto cloud = m.instantiate<sensor_msgs::PointCloud2>()) {
        stamp = cloud->header.stamp;
      } else {
        fail(topic + ": message of type " + m.getDataType() +
             " where an image or cloud was expected");
      }
      if (!out.stamps.empty() && stamp <= out.stamps.back()) {
        ++skipped;
        continue;
      }
      out.messages.push_back(m);
      out.stamps.push_back(stamp);
    }
    if (skipped > 0) {
      std::cerr << "lintel: warning: " << path << ": " << topic << ": " << skipped
                << " messages whose stamp is not after the previous one's were skipped\n";
      stats.out_of_order += skipped;
    }
  }

  void index_infos(Infos& out, const std::string& topic) {
    out.topic = topic;
    rosbag::View view(bag, rosbag::TopicQuery(topic));
    for (const rosbag::MessageInstance& m : view) {
      const auto info = m.instantiate<sensor_msgs::CameraInfo>();
      if (!info) continue;
      if (!out.stamps.empty() && info->header.stamp < out.stamps.back()) {
        ++stats.out_of_order;
        continue;
      }
      out.stamps.push_back(info->header.stamp);
      out.infos.push_back(*info);
    }
  }

  // The CameraInfo topic of `image_topic`: `given`, else its sibling camera_info.
  std::string info_topic(const std::string& given, const std::string& image_topic,
                         const std::string& param, bool required) {
    const std::string topic = given.empty() ? sibling_info_topic(image_topic) : given;
    const auto it = types.find(topic);
    if (it != types.end() && it->second == kCameraInfo) return topic;
    if (!required) return "";
    std::string infos;
    for (const auto& [t, type] : types)
      if (type == kCameraInfo) infos += (infos.empty() ? "" : ", ") + t;
    fail("no sensor_msgs/CameraInfo for " + image_topic + ": " + topic +
         " is not in the bag (CameraInfo topics: " + (infos.empty() ? "none" : infos) + "); set " +
         param);
  }

  void load_tf() {
    ros::Duration cache(1e6);  // the whole bag: every stamp stays available
    tf = std::make_unique<tf2::BufferCore>(cache);
    std::vector<std::string> tf_topics;
    for (const char* t : {"/tf", "/tf_static"}) {
      const auto it = types.find(t);
      if (it != types.end() && it->second == kTf) tf_topics.push_back(t);
    }
    if (tf_topics.empty()) return;
    rosbag::View view(bag, rosbag::TopicQuery(tf_topics));
    for (const rosbag::MessageInstance& m : view) {
      const auto message = m.instantiate<tf2_msgs::TFMessage>();
      if (!message) continue;
      const bool is_static = m.getTopic() == "/tf_static";
      for (const geometry_msgs::TransformStamped& transform : message->transforms)
        tf->setTransform(transform, "bag", is_static);
    }
  }

  void load_odometry() {
    if (topics.odom == "none") {
      topics.odom.clear();
      return;
    }
    bool any = false;
    for (const auto& [topic, type] : types) any = any || type == kOdometry;
    if (topics.odom.empty() && !any) {
      world_from_tf = !topics.world_frame.empty() && tf->_frameExists(topics.world_frame) &&
                      tf->_frameExists(topics.base_frame);
      return;
    }
    topics.odom = choose(topics.odom, kOdometry, "odometry", "odom_topic",
                         [](const std::string&) { return true; });
    rosbag::View view(bag, rosbag::TopicQuery(topics.odom));
    for (const rosbag::MessageInstance& m : view) {
      const auto odom = m.instantiate<nav_msgs::Odometry>();
      if (!odom) continue;
      if (!odom_stamps.empty() && odom->header.stamp <= odom_stamps.back()) {
        ++stats.out_of_order;
        continue;
      }
      odom_stamps.push_back(odom->header.stamp);
      odom_poses.push_back(to_eigen(odom->pose.pose));
    }
  }

  void open() {
    if (!std::filesystem::exists(path)) throw RosError(path + ": no such bag file");
    try {
      bag.open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      fail(std::string("cannot read the bag (") + e.what() +
           "); a bag cut short by a crash can be repaired with `rosbag reindex`");
    }
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections()) types[c->topic] = c->datatype;

    const auto is_color = [this](const std::string& t) {
      const std::string e = first_encoding(t);
      return !e.empty() && !is_depth_encoding(e);
    };
    const auto is_depth = [this](const std::string& t) {
      return is_depth_encoding(first_encoding(t));
    };
    switch (family) {
      case Family::Cloud:
        topics.cloud = choose(topics.cloud, kPointCloud2, "point cloud", "cloud_topic",
                              [](const std::string&) { return true; });
        index_topic(primary, topics.cloud);
        break;
      case Family::Rgbd:
        topics.color = choose(topics.color, kImage, "colour image", "color_topic", is_color);
        topics.depth = choose(topics.depth, kImage, "depth image", "depth_topic", is_depth);
        topics.color_info = info_topic(topics.color_info, topics.color, "color_info_topic", true);
        topics.depth_info = info_topic(topics.depth_info, topics.depth, "depth_info_topic", true);
        index_topic(primary, topics.color);
        index_topic(partner, topics.depth);
        index_infos(primary_info, topics.color_info);
        index_infos(partner_info, topics.depth_info);
        break;
      case Family::Image:
        topics.color = choose(topics.color, kImage, "colour image", "color_topic", is_color);
        topics.color_info = info_topic(topics.color_info, topics.color, "color_info_topic", false);
        index_topic(primary, topics.color);
        if (!topics.color_info.empty()) index_infos(primary_info, topics.color_info);
        break;
      case Family::Stereo: {
        const auto named = [&](const char* side) {
          return [&, side](const std::string& t) {
            return t.find(side) != std::string::npos && is_color(t);
          };
        };
        topics.left = choose(topics.left, kImage, "left image", "left_topic", named("left"));
        topics.right = choose(topics.right, kImage, "right image", "right_topic", named("right"));
        topics.left_info = info_topic(topics.left_info, topics.left, "left_info_topic", true);
        topics.right_info = info_topic(topics.right_info, topics.right, "right_info_topic", true);
        index_topic(primary, topics.left);
        index_topic(partner, topics.right);
        index_infos(primary_info, topics.left_info);
        index_infos(partner_info, topics.right_info);
        break;
      }
    }
    load_tf();
    load_odometry();
  }

  std::optional<Eigen::Isometry3d> odometry(const ros::Time& t) const {
    if (!odom_stamps.empty()) {
      const long i = nearest(odom_stamps, t, topics.max_dt_s);
      if (i < 0)
        throw RosError(topics.odom + ": no odometry within " + std::to_string(topics.max_dt_s) +
                       " s of t = " + stamp_text(t));
      return odom_poses[static_cast<std::size_t>(i)];
    }
    if (world_from_tf) return lookup(*tf, topics.world_frame, topics.base_frame, t);
    return std::nullopt;
  }

  sensor_msgs::Image::ConstPtr image(const StampedTopic& s, std::size_t i) const {
    auto msg = s.messages[i].instantiate<sensor_msgs::Image>();
    if (!msg)
      throw RosError(s.topic + ": cannot decode the message at t = " + stamp_text(s.stamps[i]));
    return msg;
  }

  void fill(RosFrame& f, std::size_t i, long j) {
    const ros::Time t = primary.stamps[i];
    FrameMessages m;
    m.primary_topic = primary.topic;
    m.partner_topic = partner.topic;
    m.primary_info_topic = primary_info.topic;
    m.partner_info_topic = partner_info.topic;
    if (family == Family::Cloud) {
      m.cloud = primary.messages[i].instantiate<sensor_msgs::PointCloud2>();
      if (!m.cloud)
        throw RosError(primary.topic + ": cannot decode the message at t = " + stamp_text(t));
    } else {
      m.primary = image(primary, i);
      m.primary_info = primary_info.at(t);
      if (j >= 0) {
        m.partner = image(partner, static_cast<std::size_t>(j));
        m.partner_info = partner_info.at(m.partner->header.stamp);
      }
    }
    assemble(family, m, *tf, topics, point_type, f);
    f.T_world_base = odometry(t);
  }

  std::optional<RosFrame> next() {
    while (cursor < primary.messages.size()) {
      const std::size_t i = cursor++;
      const ros::Time t = primary.stamps[i];
      long j = -1;
      if (family == Family::Rgbd || family == Family::Stereo) {
        j = nearest(partner.stamps, t, topics.max_dt_s);
        if (j < 0) {
          ++stats.unpaired;
          continue;
        }
      }
      RosFrame f;
      f.index = static_cast<std::int64_t>(stats.frames);
      f.t = t.toSec();
      f.source = primary.topic + "@" + stamp_text(t);
      try {
        fill(f, i, j);
      } catch (const std::exception& e) {  // RosError, rosbag's read errors, cv_bridge
        f.error = e.what();
        ++stats.failed;
      }
      ++stats.frames;
      return f;
    }
    return std::nullopt;
  }
};

BagFrames::BagFrames(const std::string& bag_path, Family family, Topics topics,
                     std::string point_type)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = bag_path;
  impl_->family = family;
  impl_->topics = std::move(topics);
  impl_->point_type = std::move(point_type);
  try {
    impl_->open();
  } catch (const RosError&) {
    throw;
  } catch (const std::exception& e) {  // rosbag exceptions while indexing a damaged bag
    throw RosError(bag_path + ": cannot read the bag (" + e.what() +
                   "); a bag cut short by a crash can be repaired with `rosbag reindex`");
  }
}

BagFrames::~BagFrames() = default;

std::optional<std::size_t> BagFrames::size() const {
  return impl_->primary.messages.size();
}
std::optional<RosFrame> BagFrames::next() {
  return impl_->next();
}
const StreamStats& BagFrames::stats() const {
  return impl_->stats;
}
const Topics& BagFrames::topics() const {
  return impl_->topics;
}

}  // namespace lintel::ros1
