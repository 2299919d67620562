// Writing lintel results into a ROS 1 bag (io.rosbag_sink, docs/ros.md "Bag output"). C++20
// side of the boundary, no ROS type; the implementation is ros/results_bag17.cpp (C++17).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "ros/publisher.hpp"

namespace lintel::ros1 {

struct ResultsBagOptions {
  std::filesystem::path path;  // the finished bag
  std::string input_bag;       // "" or a bag whose messages are copied in first
  ResultTopics topics;
  ResultFrames frames;
  std::string compression = "lz4";  // none | lz4 | bz2
};

// Writes to `<path>.partial` and renames it to `path` on a complete finish, so an aborted run
// never looks finished; a `path` left by an earlier run is deleted on construction (like
// io.jsonl_sink). The constructor creates parent folders, opens the bag and copies
// `input_bag` (throws RosError naming the bag when either fails).
class ResultsBagWriter {
 public:
  explicit ResultsBagWriter(const ResultsBagOptions& options);
  ~ResultsBagWriter();
  ResultsBagWriter(const ResultsBagWriter&) = delete;
  ResultsBagWriter& operator=(const ResultsBagWriter&) = delete;

  std::filesystem::path partial_path() const;
  std::size_t copied_messages() const;  // from input_bag

  // One Results and one MarkerArray at the frame's stamp (frame.t; 1 ns for t = 0, the
  // earliest time a bag holds). Throws std::invalid_argument for a non-finite number or a
  // negative or non-finite t (nothing is written), RosError when the bag cannot be written.
  void write(const FrameResults& results);
  const PublishCounts& counts() const;

  // complete: closes and renames `.partial` to `path`; otherwise closes and keeps `.partial`.
  void finish(bool complete);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lintel::ros1
