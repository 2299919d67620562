#include "ros/register.hpp"

#include <map>

namespace lintel::ros1 {

graph::NodeSpec cloud_source_spec();
graph::NodeSpec rgbd_source_spec();
graph::NodeSpec image_source_spec();
graph::NodeSpec stereo_source_spec();

void register_ros(graph::Registry& registry) {
  registry.add(cloud_source_spec());
  registry.add(rgbd_source_spec());
  registry.add(image_source_spec());
  registry.add(stereo_source_spec());
}

std::optional<std::string> ros_source_for(const std::string& io_source_type) {
  static const std::map<std::string, std::string> kCounterpart = {
      {"io.dataset_source", "ros.cloud_source"},
      {"io.pcd_source", "ros.cloud_source"},
      {"io.rgbd_source", "ros.rgbd_source"},
      {"io.image_source", "ros.image_source"},
      {"io.stereo_source", "ros.stereo_source"}};
  const auto it = kCounterpart.find(io_source_type);
  if (it == kCounterpart.end()) return std::nullopt;
  return it->second;
}

}  // namespace lintel::ros1
