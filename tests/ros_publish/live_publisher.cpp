// Publishes results through ros.publisher on a live master, for the ctest
// ros_publish.live_publisher (live_publisher.sh starts the master and the subscribers).
// Before ros::init it checks that the node refuses to start; then it publishes frame k
// (an ajar door, t = 100 + k s) every 0.1 s for `seconds`, and prints the counts. Exit 3:
// ros.publisher refused to start (no master).
//   lintel_ros_live_publisher SECONDS
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "ros/publisher.hpp"
#include "tests/ros_publish/ros_init.hpp"

namespace lintel::ros1 {
graph::NodeSpec publisher_spec();
}

int main(int argc, char** argv) {
  using namespace lintel;
  graph::Registry registry;
  registry.add(ros1::publisher_spec());
  try {
    graph::NodeHarness early(registry, "ros.publisher");
    std::cerr << "FAIL: ros.publisher started before ros::init\n";
    return 1;
  } catch (const graph::NodeError& e) {
    std::cout << "before ros::init: " << e.what() << "\n";
  }
  testing::init_ros(argc, argv, "lintel_live_test");
  if (argc != 2) {
    std::cerr << "usage: lintel_ros_live_publisher SECONDS\n";
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  int frames = 0;
  try {
    graph::NodeHarness publisher(registry, "ros.publisher", "{world_frame: map}");
    Door door;
    door.center = {2.0, -1.0, 1.0};
    door.normal = {-1, 0, 0};
    door.width = 0.85;
    door.height = 2.0;
    door.state = "ajar";
    door.angle_deg = 23.0;
    door.world_frame = true;
    publisher.feed("doors", std::make_shared<const Doors>(Doors{door}));
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      graph::FrameInfo frame;
      frame.seq = static_cast<std::uint64_t>(frames);
      frame.frame = frames;
      frame.t = 100.0 + frames;
      frame.source = "live";
      publisher.run(frame);
      ++frames;
      testing::spin_ros_once();
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    publisher.finish(true);
  } catch (const graph::NodeError& e) {
    std::cout << "after ros::init: " << e.what() << "\n";
    testing::shutdown_ros();
    return 3;
  }
  std::cout << "published " << frames << " frames: " << ros1::published_totals().summary() << "\n";
  testing::shutdown_ros();
  return ros1::published_totals().results == static_cast<std::size_t>(frames) ? 0 : 1;
}
