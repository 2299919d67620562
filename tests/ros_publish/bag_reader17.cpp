#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <stdexcept>

#include "ros/results_msg.hpp"
#include "tests/ros_publish/bag_reader.hpp"

namespace lintel::testing {

std::vector<BagMessage> read_bag(const std::string& path) {
  std::vector<BagMessage> out;
  try {
    rosbag::Bag bag(path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& instance : view) {
      BagMessage message;
      message.topic = instance.getTopic();
      message.datatype = instance.getDataType();
      message.time = instance.getTime().toSec();
      if (const auto results = instance.instantiate<lintel_msgs::Results>()) {
        const ros1::DecodedResults decoded = ros1::from_results_msg(*results);
        message.frame = decoded.frame.frame;
        message.stamp = decoded.frame.t;
        message.tf_frame = decoded.tf_frame;
        message.error = decoded.error;
        message.doors = decoded.doors;
        message.doorways = decoded.doorways;
      } else if (const auto markers = instance.instantiate<visualization_msgs::MarkerArray>()) {
        for (const visualization_msgs::Marker& marker : markers->markers) {
          message.marker_actions.push_back(marker.action);
          message.tf_frame = marker.header.frame_id;
        }
      } else if (const auto text = instance.instantiate<std_msgs::String>()) {
        message.text = text->data;
      }
      out.push_back(std::move(message));
    }
  } catch (const rosbag::BagException& e) {
    std::string message = path;
    message += ": ";
    message += e.what();
    throw std::runtime_error(message);
  }
  return out;
}

void write_chatter_bag(const std::string& path, int count) {
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  for (int i = 0; i < count; ++i) {
    std_msgs::String text;
    text.data = "hello " + std::to_string(i);
    bag.write("/chatter", ros::Time(1.0 + i), text);
  }
  bag.close();
}

}  // namespace lintel::testing
