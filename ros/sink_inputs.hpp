// The inputs ros.publisher and io.rosbag_sink share with io.jsonl_sink (C++20, no ROS type):
// the four result ports, declared once, and the FrameResults of one frame read from them.
#pragma once

#include <memory>

#include "graph/node.hpp"
#include "nodes/common/results.hpp"
#include "ros/publisher.hpp"

namespace lintel::ros1 {

inline constexpr graph::Input<Doors> kSinkDoors{"doors", "door leaves"};
inline constexpr graph::Input<Doorways> kSinkDoorways{"doorways", "open doorways"};
inline constexpr graph::Input<Handles> kSinkHandles{"handles", "handles found on their own"};
inline constexpr graph::Input<Boxes> kSinkBoxes{"boxes", "image boxes (Results only)"};

// Adds the four ports, all optional, and the frame parameters (world_frame, base_frame).
inline graph::SpecBuilder& add_result_inputs(graph::SpecBuilder& builder) {
  return builder.input(kSinkDoors, /*optional=*/true)
      .input(kSinkDoorways, /*optional=*/true)
      .input(kSinkHandles, /*optional=*/true)
      .input(kSinkBoxes, /*optional=*/true)
      .param_string("world_frame", "odom",
                    "tf frame of results in the world frame (doors with frame_id world)")
      .param_string("base_frame", "base_link", "tf frame of results in the base frame");
}

inline ResultFrames result_frames(const graph::Params& params) {
  return {params.get_string("world_frame"), params.get_string("base_frame")};
}

// The values of one frame. The shared_ptrs keep them alive while `view` points at them.
struct SinkFrame {
  std::shared_ptr<const Doors> doors;
  std::shared_ptr<const Doorways> doorways;
  std::shared_ptr<const Handles> handles;
  std::shared_ptr<const Boxes> boxes;
  FrameResults view;
};

inline SinkFrame read_sink_frame(const graph::ProcessContext& ctx) {
  SinkFrame out;
  out.view.frame = ctx.frame();
  if (const std::string* failure = ctx.failure()) {
    out.view.error = *failure;
    return out;
  }
  out.doors = ctx.get(kSinkDoors);
  out.doorways = ctx.get(kSinkDoorways);
  out.handles = ctx.get(kSinkHandles);
  out.boxes = ctx.get(kSinkBoxes);
  out.view.doors = out.doors.get();
  out.view.doorways = out.doorways.get();
  out.view.handles = out.handles.get();
  out.view.boxes = out.boxes.get();
  return out;
}

}  // namespace lintel::ros1
