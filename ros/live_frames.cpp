// Live frames from a running ROS 1 master (ros/frames.hpp, open_live; docs/ros.md "Live node").
// C++17: includes roscpp.
//
// Callbacks run on roscpp's spinner threads and only keep message pointers. A primary message
// (cloud, colour, left) is paired when the partner topic (depth, right) has a message within
// max_dt_s and one at or after its stamp (so a nearer one cannot still come), the odometry has
// passed its stamp and tf knows its sensor frame; after kWaitS of wall time it is paired with
// what has come (unpaired, counted and dropped, without a partner). Paired frames wait for the
// graph in a queue of at most LiveOptions::queue frames that drops the oldest beyond that
// (counted), so latency stays bounded when the graph is slower than the sensor; next() converts
// a frame on the graph's thread.
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>

#include "ros/convert17.hpp"
#include "ros/frames.hpp"

namespace lintel::ros1 {
namespace {

constexpr std::size_t kBuffer = 30;  // partner messages kept for pairing
// roscpp's own queue per image or cloud subscription. The callbacks only keep pointers (the
// conversion runs on the graph's thread), so it fills only if the callback threads stall;
// what roscpp drops there lintel never sees, and cannot count.
constexpr std::uint32_t kRosQueue = 10;
// How long a frame waits (wall time) for its partner or its odometry to pass its stamp before it
// is completed with what has come (topics stop, or arrive out of step).
constexpr double kWaitS = 0.5;

std::unique_ptr<ros::AsyncSpinner> g_spinner;
std::atomic<bool> g_stop{false};
std::atomic<std::int64_t> g_frame_limit{0};

class LiveFrames final : public FrameStream {
 public:
  LiveFrames(Family family, Topics topics, std::string point_type, LiveOptions options)
      : family_(family),
        topics_(std::move(topics)),
        point_type_(std::move(point_type)),
        options_(options),
        tf_(ros::Duration(30.0)) {
    if (topics_.color_info.empty()) topics_.color_info = sibling_info_topic(topics_.color);
    if (topics_.depth_info.empty()) topics_.depth_info = sibling_info_topic(topics_.depth);
    if (topics_.left_info.empty()) topics_.left_info = sibling_info_topic(topics_.left);
    if (topics_.right_info.empty()) topics_.right_info = sibling_info_topic(topics_.right);
    if (topics_.odom.empty()) topics_.odom = default_topics().odom;
    ros::NodeHandle nh;
    const auto sub_tf = [&](const char* topic, bool is_static) {
      subs_.push_back(nh.subscribe<tf2_msgs::TFMessage>(
          topic, 100, [this, is_static](const tf2_msgs::TFMessage::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            for (const auto& t : msg->transforms) tf_.setTransform(t, "live", is_static);
          }));
    };
    sub_tf("/tf", false);
    sub_tf("/tf_static", true);
    if (topics_.odom != "none")
      subs_.push_back(nh.subscribe<nav_msgs::Odometry>(
          topics_.odom, 50, [this](const nav_msgs::Odometry::ConstPtr& msg) {
            std::lock_guard<std::mutex> lock(mutex_);
            odom_.push_back(msg);
            if (odom_.size() > 200) odom_.pop_front();
            resolve();
          }));
    switch (family_) {
      case Family::Cloud:
        primary_topic_ = topics_.cloud;
        subs_.push_back(nh.subscribe<sensor_msgs::PointCloud2>(
            topics_.cloud, kRosQueue, [this](const sensor_msgs::PointCloud2::ConstPtr& msg) {
              std::lock_guard<std::mutex> lock(mutex_);
              push_pending({msg, nullptr});
            }));
        break;
      case Family::Rgbd:
        subscribe_images(nh, topics_.color, topics_.color_info, topics_.depth, topics_.depth_info);
        break;
      case Family::Image:
        subscribe_images(nh, topics_.color, topics_.color_info, "", "");
        break;
      case Family::Stereo:
        subscribe_images(nh, topics_.left, topics_.left_info, topics_.right, topics_.right_info);
        break;
    }
  }

  ~LiveFrames() override {
    for (ros::Subscriber& s : subs_) s.shutdown();
  }

  std::optional<RosFrame> next() override {
    Paired paired;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const std::int64_t limit = g_frame_limit.load();
      if (limit > 0 && static_cast<std::int64_t>(stats_.frames) >= limit) return std::nullopt;
      while (ready_.empty()) {
        if (!ros::ok() || g_stop.load()) return std::nullopt;
        ready_cv_.wait_for(lock, std::chrono::milliseconds(50));
        resolve();  // frames whose wait for a partner, odometry or tf has run out
      }
      paired = std::move(ready_.front());
      ready_.pop_front();
    }
    // Converted here, on the graph's thread, so that the callbacks only keep pointers and
    // roscpp's own queues never overflow behind a slow conversion.
    RosFrame f;
    f.t = paired.messages.primary ? paired.messages.primary->header.stamp.toSec()
                                  : paired.messages.cloud->header.stamp.toSec();
    f.source = paired.source;
    f.error = paired.error;
    f.T_world_base = paired.T_world_base;
    if (f.error.empty()) {
      try {
        paired.messages.primary_info = paired.primary_info.get();
        paired.messages.partner_info = paired.partner_info.get();
        assemble(family_, paired.messages, tf_, topics_, point_type_, f);
      } catch (const std::exception& e) {
        f.error = e.what();
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    f.index = static_cast<std::int64_t>(stats_.frames++);
    if (!f.error.empty()) ++stats_.failed;
    return f;
  }

  const StreamStats& stats() const override { return stats_; }
  const Topics& topics() const override { return topics_; }

 private:
  // A frame's messages, paired, waiting for the graph.
  struct Paired {
    FrameMessages messages;
    sensor_msgs::CameraInfo::ConstPtr primary_info, partner_info;
    std::string source;
    std::optional<Eigen::Isometry3d> T_world_base;
    std::string error;
  };

  struct Pending {
    sensor_msgs::PointCloud2::ConstPtr cloud;
    sensor_msgs::Image::ConstPtr image;
    ros::WallTime arrived = ros::WallTime::now();
    ros::Time stamp() const { return cloud ? cloud->header.stamp : image->header.stamp; }
  };

  void subscribe_images(ros::NodeHandle& nh, const std::string& primary,
                        const std::string& primary_info, const std::string& partner,
                        const std::string& partner_info) {
    primary_topic_ = primary;
    partner_topic_ = partner;
    primary_info_topic_ = primary_info;
    partner_info_topic_ = partner_info;
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        primary, kRosQueue, [this](const sensor_msgs::Image::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          push_pending({nullptr, msg});
        }));
    subs_.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        primary_info, 2, [this](const sensor_msgs::CameraInfo::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          primary_info_ = msg;
        }));
    if (partner.empty()) return;
    subs_.push_back(nh.subscribe<sensor_msgs::Image>(
        partner, kRosQueue, [this](const sensor_msgs::Image::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!partners_.empty() && msg->header.stamp <= partners_.back()->header.stamp) {
            ++stats_.out_of_order;
            return;
          }
          partners_.push_back(msg);
          if (partners_.size() > kBuffer) partners_.pop_front();
          resolve();
        }));
    subs_.push_back(nh.subscribe<sensor_msgs::CameraInfo>(
        partner_info, 2, [this](const sensor_msgs::CameraInfo::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          partner_info_ = msg;
        }));
  }

  // Under mutex_.
  void push_pending(Pending p) {
    if (!pending_.empty() && p.stamp() <= pending_.back().stamp()) {
      ++stats_.out_of_order;
      return;
    }
    pending_.push_back(std::move(p));
    while (pending_.size() > options_.queue + 1) {  // the graph and the partner lag behind
      pending_.pop_front();
      ++stats_.dropped_live;
    }
    resolve();
  }

  // Under mutex_: completes the pending frames that can be completed, in order.
  void resolve() {
    while (!pending_.empty()) {
      const Pending& p = pending_.front();
      const ros::Time t = p.stamp();
      const bool waited = (ros::WallTime::now() - p.arrived).toSec() > kWaitS;
      // Odometry at or after the stamp (or none at all) before the frame is completed.
      if (!waited && !odom_.empty() && odom_.back()->header.stamp < t) return;
      sensor_msgs::Image::ConstPtr partner;
      if (!partner_topic_.empty()) {
        double best = topics_.max_dt_s;
        bool passed = false;
        for (const auto& m : partners_) {
          const double dt = std::abs((m->header.stamp - t).toSec());
          if (dt <= best) {
            best = dt;
            partner = m;
          }
          passed = passed || m->header.stamp >= t;
        }
        if (!passed && !waited) return;  // a nearer partner may still come
        if (!partner) {
          ++stats_.unpaired;
          pending_.pop_front();
          continue;
        }
      }
      // The sensor frames in tf (a /tf_static may come after the first images).
      if (!waited) {
        const std::string& frame = p.cloud ? p.cloud->header.frame_id : p.image->header.frame_id;
        if (frame != topics_.base_frame && !tf_.canTransform(topics_.base_frame, frame, t)) return;
      }
      Paired paired;
      paired.source = primary_topic_ + "@" + stamp_text(t);
      paired.messages.cloud = p.cloud;
      paired.messages.primary = p.image;
      paired.messages.partner = partner;
      if (!(family_ == Family::Image && !primary_info_)) paired.primary_info = primary_info_;
      paired.partner_info = partner_info_;
      paired.messages.primary_topic = primary_topic_;
      paired.messages.partner_topic = partner_topic_;
      paired.messages.primary_info_topic = primary_info_topic_;
      paired.messages.partner_info_topic = partner_info_topic_;
      try {
        paired.T_world_base = odometry(t);
      } catch (const std::exception& e) {
        paired.error = e.what();
      }
      pending_.pop_front();
      ready_.push_back(std::move(paired));
      while (ready_.size() > options_.queue) {
        ready_.pop_front();
        ++stats_.dropped_live;
      }
      ready_cv_.notify_one();
    }
  }

  // Under mutex_.
  std::optional<Eigen::Isometry3d> odometry(const ros::Time& t) const {
    const nav_msgs::Odometry* best = nullptr;
    double best_dt = topics_.max_dt_s;
    for (const auto& o : odom_) {
      const double dt = std::abs((o->header.stamp - t).toSec());
      if (dt <= best_dt) {
        best_dt = dt;
        best = o.get();
      }
    }
    if (best != nullptr) return to_eigen(best->pose.pose);
    if (!odom_.empty())
      throw RosError(topics_.odom + ": no odometry within " + std::to_string(topics_.max_dt_s) +
                     " s of t = " + stamp_text(t));
    if (!topics_.world_frame.empty() && tf_._frameExists(topics_.world_frame))
      return lookup(tf_, topics_.world_frame, topics_.base_frame, t);
    return std::nullopt;
  }

  Family family_;
  Topics topics_;
  std::string point_type_;
  LiveOptions options_;
  std::string primary_topic_, partner_topic_, primary_info_topic_, partner_info_topic_;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::condition_variable ready_cv_;
  tf2::BufferCore tf_;
  std::deque<nav_msgs::Odometry::ConstPtr> odom_;
  std::deque<Pending> pending_;
  std::deque<sensor_msgs::Image::ConstPtr> partners_;
  sensor_msgs::CameraInfo::ConstPtr primary_info_, partner_info_;
  std::deque<Paired> ready_;
  StreamStats stats_;
};

}  // namespace

std::unique_ptr<FrameStream> open_live(Family family, Topics topics, std::string point_type,
                                       LiveOptions options) {
  if (!ros::isInitialized())
    throw RosError("live input needs ROS to be initialised: run the pipeline with `lintel ros`");
  return std::make_unique<LiveFrames>(family, std::move(topics), std::move(point_type), options);
}

bool init_ros(const std::string& node_name, const std::vector<std::string>& remappings,
              double master_timeout_s, std::string* error) {
  ros::M_string remap;
  for (const std::string& r : remappings) {
    const std::size_t at = r.find(":=");
    if (at != std::string::npos && at > 0) remap[r.substr(0, at)] = r.substr(at + 2);
  }
  ros::init(remap, node_name, ros::init_options::NoSigintHandler);
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(master_timeout_s);
  while (!ros::master::check()) {
    if (ros::WallTime::now() > until) {
      *error = "no ROS master at " + ros::master::getURI() + " after " +
               std::to_string(master_timeout_s) + " s (start roscore, or set ROS_MASTER_URI)";
      return false;
    }
    ros::WallDuration(0.1).sleep();
  }
  ros::start();
  g_spinner = std::make_unique<ros::AsyncSpinner>(2);
  g_spinner->start();
  return true;
}

void shutdown_ros() {
  // roscpp sends on its own thread and has no flush: give the last published messages time to
  // leave before the connections close. Without it the last Results of a --max-frames run was
  // seen lost; with 0.5 s it still was on a machine loaded 5x its cores, and with 1.5 s once on
  // a machine running two trainings beside the test suite (2 cores, ~4 busy processes).
  if (ros::isStarted()) ros::WallDuration(3.0).sleep();
  if (g_spinner) g_spinner->stop();
  g_spinner.reset();
  if (ros::isStarted()) ros::shutdown();
}

bool ros_ok() {
  return ros::ok();
}

std::vector<std::string> private_param_strings(const std::string& name) {
  ros::NodeHandle node("~");
  std::vector<std::string> list;
  if (node.getParam(name, list)) return list;
  std::string one;
  if (node.getParam(name, one)) return {one};
  if (node.hasParam(name))
    throw RosError("private parameter ~" + name + " must be a string or a list of strings");
  return {};
}

void set_live_frame_limit(std::int64_t frames) {
  g_frame_limit.store(frames);
}

void request_live_stop() {
  g_stop.store(true);
}

}  // namespace lintel::ros1
