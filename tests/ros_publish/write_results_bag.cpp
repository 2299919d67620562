// Writes a small results bag with ros1::ResultsBagWriter (the code io.rosbag_sink uses) for
// the ctest that reads it back with ROS's own Python tools (`rostopic echo -b`), which decode
// it through the generated lintel_msgs module, and for ros/markers_svg.py's picture in
// docs/ros.md: an ajar door with its handle, a closed door and a doorway, two frames.
//   lintel_ros_write_results_bag OUT.bag
#include <cmath>
#include <iostream>

#include "ros/results_bag.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: lintel_ros_write_results_bag OUT.bag\n";
    return 2;
  }
  using namespace lintel;
  Door door;
  // The leaf turned 23 degrees about its hinge (corners left out: drawn from the normal).
  door.center = {2.0, -1.0, 1.0};
  door.normal = Eigen::Vector3d(-std::cos(0.401), std::sin(0.401), 0);
  door.width = 0.85;
  door.height = 2.0;
  door.state = "ajar";
  door.angle_deg = 23.0;
  door.score = 0.7;
  door.handle =
      Handle{{2.07, -0.70, 1.0}, {-0.39, -0.92, 0}, 0.6, "geometry", 40, std::nullopt, ""};
  Door closed;
  closed.center = {3.0, 1.2, 1.0};
  closed.normal = {-1, 0, 0};
  closed.width = 0.9;
  closed.height = 2.0;
  closed.corners = {{3, 0.75, 0}, {3, 1.65, 0}, {3, 1.65, 2}, {3, 0.75, 2}};
  closed.state = "closed";
  closed.score = 0.9;
  const Doors doors{door, closed};
  Doorway doorway;
  doorway.center = {2.5, -2.6, 0.0};
  doorway.normal = Eigen::Vector3d(-1, 0.3, 0).normalized();
  doorway.width = 0.92;
  doorway.score = 0.6;
  const Doorways doorways{doorway};
  ros1::ResultsBagOptions options;
  options.path = argv[1];
  ros1::ResultsBagWriter writer(options);
  for (int i = 0; i < 2; ++i) {
    ros1::FrameResults results;
    results.frame.frame = i;
    results.frame.t = 10.0 + i;
    results.frame.source = "sample";
    results.doors = &doors;
    results.doorways = &doorways;
    writer.write(results);
  }
  writer.finish(true);
  std::cout << writer.counts().summary() << "\n";
  return 0;
}
