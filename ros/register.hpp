// The ROS 1 adapter's graph nodes (docs/ros.md) and what the CLI needs to use them. C++20; no
// ROS header (see ros/frames.hpp for why).
#pragma once

#include <optional>
#include <string>

#include "graph/diagnostics.hpp"
#include "graph/pipeline.hpp"
#include "graph/registry.hpp"

namespace lintel::ros1 {

// Registers the ros.* node types.
void register_ros(graph::Registry& registry);

// The ros.* source that reads a bag (or a live subscription) for the pipeline's io source type:
// io.dataset_source and io.pcd_source -> ros.cloud_source, io.rgbd_source -> ros.rgbd_source,
// io.image_source -> ros.image_source, io.stereo_source -> ros.stereo_source; nullopt for a
// source type with no ROS counterpart.
std::optional<std::string> ros_source_for(const std::string& io_source_type);

// Replaces the pipeline's source by its ros.* counterpart (same id, so every input naming it
// still resolves): parameters the ros source also has are kept, the others are dropped with a
// warning naming them; the robot profile's `ros:` parameters are added where the pipeline or
// --set did not give them; `live` sets its live parameter. An error when the source has no ROS
// counterpart. Returns false when it added an error.
bool use_ros_source(graph::PipelineDoc& doc, const graph::Registry& registry, bool live,
                    graph::Diagnostics& diagnostics);

}  // namespace lintel::ros1
