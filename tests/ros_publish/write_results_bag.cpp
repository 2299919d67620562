// Writes a small results bag with ros1::ResultsBagWriter (the code io.rosbag_sink uses) for
// the ctest that reads it back with ROS's own Python tools (`rostopic echo -b`), which decode
// it through the generated lintel_msgs module.
//   lintel_ros_write_results_bag OUT.bag
#include <iostream>

#include "ros/results_bag.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: lintel_ros_write_results_bag OUT.bag\n";
    return 2;
  }
  using namespace lintel;
  Door door;
  door.center = {2.0, -1.0, 1.0};
  door.normal = {-1, 0, 0};
  door.width = 0.85;
  door.height = 2.0;
  door.state = "ajar";
  door.angle_deg = 23.0;
  door.score = 0.7;
  door.handle = Handle{{1.95, -0.7, 1.0}, {0, 1, 0}, 0.6, "geometry", 40, std::nullopt};
  const Doors doors{door};
  ros1::ResultsBagOptions options;
  options.path = argv[1];
  ros1::ResultsBagWriter writer(options);
  for (int i = 0; i < 2; ++i) {
    ros1::FrameResults results;
    results.frame.frame = i;
    results.frame.t = 10.0 + i;
    results.frame.source = "sample";
    results.doors = &doors;
    writer.write(results);
  }
  writer.finish(true);
  std::cout << writer.counts().summary() << "\n";
  return 0;
}
