// ros::init and shutdown without ROS types, for the C++20 live test program.
#pragma once

namespace lintel::testing {

void init_ros(int& argc, char** argv, const char* node_name);
void spin_ros_once();
void shutdown_ros();

}  // namespace lintel::testing
