// Reader for results JSON Lines (docs/formats.md, "Results", version 1): one object per frame,
// or a failed-frame line {"frame", "t", "source", "error"}. Strict about the fields evaluation
// uses (throws EvalError "file:line: ..."), ignores fields it does not know, and rejects a
// line whose optional `version` is not 1.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lintel::groundtruth {

struct PredictedHandle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double score = 0;
  std::string side;  // left | right (a lever's free end, seen from the camera); empty: not given
};

// Extension `doors[].track` of a door tracker (docs/evaluation.md, "Tracking"): read leniently,
// a malformed field is left unset and named in `problems` (the tracking metric warns).
struct PredictedTrack {
  std::string status;         // init | updated | predicted | suspended | lost; empty when not given
  std::optional<double> iou;  // selected box vs re-projected validation box; null: none
  std::optional<std::int64_t> measurements;  // updates so far
  std::string strategy;                      // conservative | bold | aggressive | dummy
  std::string hinge;                         // left | right | unknown
  std::optional<bool> complete;
  std::vector<std::string> updated_blocks;  // "door", "handle"
  std::vector<std::string> problems;        // "doors[0].track.iou: must be a number or null"
};

struct PredictedDoor {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0, height = 0;
  std::string state;
  double score = 0;
  std::optional<PredictedHandle> handle;
  std::optional<PredictedTrack> track;  // trackers only
};

struct PredictedDoorway {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
  double score = 0;
};

struct PredictedBox {
  std::string class_name;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels
  double score = 0;
};

struct PredictedFrame {
  std::int64_t frame = 0;
  double t = 0;
  std::string source;
  bool world = false;                // frame_id "world"; false: "base" (default)
  std::optional<std::string> error;  // failed frame: no detections
  std::vector<PredictedDoor> doors;
  std::vector<PredictedDoorway> doorways;
  std::vector<PredictedHandle> handles;
  std::vector<PredictedBox> boxes;
  int line = 0;  // 1-based line in the file
};

struct Predictions {
  std::filesystem::path file;
  std::vector<PredictedFrame> frames;  // in file order; frame numbers unique

  std::string where(const PredictedFrame& frame) const;  // "file:line"
};

Predictions read_predictions(const std::filesystem::path& file);

// Moves a base-frame result into the world frame (points by T, directions by its rotation);
// sets world = true. Box pixels are untouched.
void move_to_world(PredictedFrame& frame, const Eigen::Isometry3d& T_world_base);

}  // namespace lintel::groundtruth
