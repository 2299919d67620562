// The results JSON Lines format (docs/formats.md, "Results", version 1): building one line
// per frame and writing lines to `<path>.partial`, renamed to `path` only when the run
// completes, so an aborted run never looks finished. Used by io.jsonl_sink; exposed so
// tests and tools can produce the same lines.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "graph/types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::io {

// The `cloud` extension field: counts and the bounding box of the finite points.
struct CloudSummary {
  std::uint64_t points = 0;
  std::uint64_t finite = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::optional<std::array<double, 3>> min, max;  // nullopt when no point is finite
};

// Summarises a packet holding CloudXYZ, CloudXYZI or CloudXYZRGB.
CloudSummary summarize_cloud(const graph::Packet& cloud);

// One results line (no trailing newline). Null pointers give empty arrays (and no `cloud`
// field). Throws graph::NodeError naming the field when a number is not finite.
std::string result_line(const graph::FrameInfo& frame, const Doors* doors, const Doorways* doorways,
                        const Handles* handles, const Boxes* boxes, const CloudSummary* cloud);

// The line of a failed frame: {"frame", "t", "source", "error"} and no result arrays.
std::string failed_frame_line(const graph::FrameInfo& frame, const std::string& error);

class JsonlWriter {
 public:
  // Creates parent folders and opens `<path>.partial` (truncating it).
  explicit JsonlWriter(std::filesystem::path path);
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path partial_path() const;

  // Appends `line` and a newline, and flushes so a crash loses at most the current line.
  void write(const std::string& line);
  // complete: closes and renames .partial to path; otherwise closes and keeps .partial.
  void finish(bool complete);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  bool finished_ = false;
};

}  // namespace lintel::io
