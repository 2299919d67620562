// lintel results <-> lintel_msgs/Results (msg/, docs/ros.md "Results message"). C++17 only:
// it names the generated message types, so only lintel_ros17 and C++17 tests include it.
#pragma once

#include <lintel_msgs/Results.h>
#include <ros/time.h>

#include <string>

#include "ros/publisher.hpp"

namespace lintel::ros1 {

// Whether the doors' coordinates are in the world frame (all of them) or the base frame (all
// of them, or no doors); throws std::invalid_argument when they mix, as io.jsonl_sink does.
bool results_in_world(const Doors* doors);

// The tf frame name of the results: frames.world_frame or frames.base_frame.
std::string results_tf_frame(const FrameResults& results, const ResultFrames& frames);

// The frame time as a message stamp. Throws std::invalid_argument for a negative or non-finite t.
ros::Time frame_stamp(double t);

// The message of one frame: header (stamp = frame.t, frame_id = results_tf_frame), frame,
// source, frame_id "world" | "base", the four arrays (empty for a null pointer), error.
// Throws std::invalid_argument naming the field ("doors[0].width is not finite") for a number
// that is not finite, like the JSON Lines writer.
lintel_msgs::Results to_results_msg(const FrameResults& results, const ResultFrames& frames);

// The other way, for reading results back from a bag. Door::world_frame follows frame_id.
struct DecodedResults {
  graph::FrameInfo frame;  // seq stays 0; t from header.stamp
  std::string tf_frame;    // header.frame_id
  Doors doors;
  Doorways doorways;
  Handles handles;
  Boxes boxes;
  std::string error;
};
DecodedResults from_results_msg(const lintel_msgs::Results& msg);

}  // namespace lintel::ros1
