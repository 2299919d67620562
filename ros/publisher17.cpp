// ResultsPublisher (ros/publisher.hpp): C++17, the side that includes roscpp.
#include <ros/master.h>
#include <ros/ros.h>

#include <mutex>
#include <sstream>

#include "ros/frames.hpp"
#include "ros/markers.hpp"
#include "ros/publisher.hpp"
#include "ros/results_msg.hpp"

namespace lintel::ros1 {
namespace {

std::mutex totals_mutex;
PublishCounts totals;

void add_to(PublishCounts& counts, const lintel_msgs::Results& results,
            const visualization_msgs::MarkerArray& markers, bool send_results, bool send_markers) {
  if (send_results) {
    ++counts.results;
    if (!results.error.empty()) ++counts.failed_frames;
  }
  if (send_markers) {
    ++counts.marker_arrays;
    counts.markers += markers.markers.size();
  }
}

}  // namespace

std::string PublishCounts::summary() const {
  std::ostringstream line;
  line << results << " Results, " << marker_arrays << " MarkerArray (" << markers << " markers), "
       << failed_frames << " failed frames";
  return line.str();
}

bool ros_initialized() {
  return ros::isInitialized();
}

PublishCounts published_totals() {
  const std::lock_guard<std::mutex> lock(totals_mutex);
  return totals;
}

struct ResultsPublisher::Impl {
  ResultTopics topics;
  ResultFrames frames;
  std::unique_ptr<ros::NodeHandle> node, private_node;
  ros::Publisher markers, results;
  PublishCounts counts;
};

namespace {

// A "~name" topic is private to the node (/<node name>/name), which NodeHandle accepts only
// through a private handle.
template <class Message>
ros::Publisher advertise(ros::NodeHandle& node, ros::NodeHandle& private_node,
                         const std::string& topic) {
  constexpr std::uint32_t kQueue = 10;
  if (topic.rfind('~', 0) == 0) {
    const std::size_t skip = topic.rfind("~/", 0) == 0 ? 2 : 1;
    return private_node.advertise<Message>(topic.substr(skip), kQueue);
  }
  return node.advertise<Message>(topic, kQueue);
}

}  // namespace

ResultsPublisher::ResultsPublisher(ResultTopics topics, ResultFrames frames)
    : impl_(std::make_unique<Impl>()) {
  if (!ros::isInitialized()) {
    throw RosError(
        "ROS is not initialised: ros.publisher publishes on a ROS master and runs only under "
        "`lintel ros` (which calls ros::init); to keep results without a master, use "
        "io.rosbag_sink or io.jsonl_sink");
  }
  // Advertising contacts the master and would retry forever without one (shared/ros1.md).
  if (!ros::master::check()) {
    std::ostringstream message;
    message << "no ROS master at " << ros::master::getURI()
            << ": start roscore, or set ROS_MASTER_URI to the running master";
    throw RosError(message.str());
  }
  impl_->topics = std::move(topics);
  impl_->frames = std::move(frames);
  impl_->node = std::make_unique<ros::NodeHandle>();
  impl_->private_node = std::make_unique<ros::NodeHandle>("~");
  if (!impl_->topics.markers.empty())
    impl_->markers = advertise<visualization_msgs::MarkerArray>(*impl_->node, *impl_->private_node,
                                                                impl_->topics.markers);
  if (!impl_->topics.results.empty())
    impl_->results =
        advertise<lintel_msgs::Results>(*impl_->node, *impl_->private_node, impl_->topics.results);
}

ResultsPublisher::~ResultsPublisher() = default;

void ResultsPublisher::publish(const FrameResults& results) {
  // Both messages are built before either is sent, so a bad number sends nothing.
  const lintel_msgs::Results message = to_results_msg(results, impl_->frames);
  const visualization_msgs::MarkerArray markers = results_markers(results, impl_->frames);
  const bool send_results = !impl_->topics.results.empty();
  const bool send_markers = !impl_->topics.markers.empty();
  if (send_results) impl_->results.publish(message);
  if (send_markers) impl_->markers.publish(markers);
  add_to(impl_->counts, message, markers, send_results, send_markers);
  const std::lock_guard<std::mutex> lock(totals_mutex);
  add_to(totals, message, markers, send_results, send_markers);
}

const PublishCounts& ResultsPublisher::counts() const {
  return impl_->counts;
}

}  // namespace lintel::ros1
