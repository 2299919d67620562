// The ROS 1 adapter's graph nodes (docs/ros.md) and what the CLI needs to use them. C++20; no
// ROS header (see ros/frames.hpp for why).
#pragma once

#include <optional>
#include <string>

#include "graph/registry.hpp"

namespace lintel::ros1 {

// Registers the ros.* node types.
void register_ros(graph::Registry& registry);

// The ros.* source that reads a bag (or a live subscription) for the pipeline's io source type:
// io.dataset_source and io.pcd_source -> ros.cloud_source, io.rgbd_source -> ros.rgbd_source,
// io.image_source -> ros.image_source, io.stereo_source -> ros.stereo_source; nullopt for a
// source type with no ROS counterpart.
std::optional<std::string> ros_source_for(const std::string& io_source_type);

}  // namespace lintel::ros1
