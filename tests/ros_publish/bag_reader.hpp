// Reading and writing test bags without ROS types in the header, so the C++20 tests of
// io.rosbag_sink can check what it wrote (bag_reader17.cpp is compiled as C++17).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nodes/common/results.hpp"

namespace lintel::testing {

// One message of a bag, in View order (time order).
struct BagMessage {
  std::string topic;
  std::string datatype;  // e.g. "lintel_msgs/Results"
  double time = 0;       // record time, s
  // lintel_msgs/Results: the decoded results; visualization_msgs/MarkerArray: its markers'
  // actions (0 ADD, 3 DELETEALL) and frame ids; std_msgs/String: text.
  std::int64_t frame = 0;
  double stamp = 0;  // header stamp (Results)
  std::string tf_frame, error, text;
  Doors doors;
  Doorways doorways;
  std::vector<int> marker_actions;
};

// Throws std::runtime_error when the bag cannot be read.
std::vector<BagMessage> read_bag(const std::string& path);

// A bag with `count` std_msgs/String messages on /chatter at t = 1, 2, ... s ("hello 0", ...).
void write_chatter_bag(const std::string& path, int count);

}  // namespace lintel::testing
