// Publishing lintel results on ROS topics (ros.publisher, docs/ros.md "Markers", "Results
// message"). C++20 side of the boundary: no ROS type here (ros/frames.hpp says why); the
// implementation is ros/publisher17.cpp, compiled as C++17.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "graph/types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::ros1 {

// The results of one frame as a sink receives them. A null pointer is an input that is not
// connected (an empty array in the message); `error` not empty marks a failed frame, whose
// message carries the error and no results.
struct FrameResults {
  graph::FrameInfo frame;
  const Doors* doors = nullptr;
  const Doorways* doorways = nullptr;
  const Handles* handles = nullptr;
  const Boxes* boxes = nullptr;
  std::string error;
};

// The tf frame names the results are stamped with: `world_frame` when the doors are in the
// world frame (Door::world_frame, the JSON `frame_id` "world"), `base_frame` otherwise.
struct ResultFrames {
  std::string world_frame = "odom";
  std::string base_frame = "base_link";
};

// Topic names; "" for a topic that is not published.
struct ResultTopics {
  std::string markers = "/lintel/markers";  // visualization_msgs/MarkerArray
  std::string results = "/lintel/results";  // lintel_msgs/Results
};

// Messages sent, for the closing summary of `lintel ros`.
struct PublishCounts {
  std::size_t results = 0;        // lintel_msgs/Results messages
  std::size_t marker_arrays = 0;  // visualization_msgs/MarkerArray messages
  std::size_t markers = 0;        // markers in them, DELETEALL ones included
  std::size_t failed_frames = 0;  // of the Results, those of failed frames
  // One line, e.g. "120 Results, 120 MarkerArray (1480 markers), 2 failed frames".
  std::string summary() const;
};

// True once the application has called ros::init (the `lintel ros` command does).
bool ros_initialized();

// Advertises the topics on construction. Throws RosError (ros/frames.hpp) when ROS was not
// initialised or the master cannot be reached, naming what to do; never blocks waiting for
// the master.
class ResultsPublisher {
 public:
  ResultsPublisher(ResultTopics topics, ResultFrames frames);
  ~ResultsPublisher();
  ResultsPublisher(const ResultsPublisher&) = delete;
  ResultsPublisher& operator=(const ResultsPublisher&) = delete;

  // Publishes the frame's Results and MarkerArray, stamped with frame.t. Throws
  // std::invalid_argument naming the field when a number is not finite (nothing is sent).
  void publish(const FrameResults& results);
  const PublishCounts& counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The totals over every ResultsPublisher of the process (the CLI prints them after the run).
PublishCounts published_totals();

}  // namespace lintel::ros1
