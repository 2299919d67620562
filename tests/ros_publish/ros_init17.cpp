// ros::init for the live test program (C++17: it includes roscpp), what `lintel ros` does for
// the real command.
#include <ros/ros.h>

#include "tests/ros_publish/ros_init.hpp"

namespace lintel::testing {

void init_ros(int& argc, char** argv, const char* node_name) {
  ros::init(argc, argv, node_name, ros::init_options::NoSigintHandler);
}

void spin_ros_once() {
  ros::spinOnce();
}

void shutdown_ros() {
  ros::shutdown();
}

}  // namespace lintel::testing
