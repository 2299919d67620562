// Handles on their own, per camera frame (the handle paper, door-handle-cnn-rgbd.md, "Results":
// localisation error of the handle centre; issue targets by viewing distance): every handle the
// camera sees (groundtruth.json frames[].handles_in_view) against the handles a pipeline reports
// (results `handles`, and `doors[].handle` of door pipelines, so box-based handle centres are
// scored the same way). Definitions: docs/evaluation.md, "Handles in view".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "groundtruth/eval.hpp"
#include "groundtruth/eval_frame.hpp"

namespace lintel::groundtruth {

struct HandleObservation {
  std::int64_t frame = 0;
  std::string door, type;      // type: lever | knob
  double distance_m = 0;       // camera origin to the true grasp point
  bool found = false;          // a predicted handle within handle_match_radius_m
  double error_m = 0;          // |predicted - true| grasp point, when found
  bool within = false;         // ... and within the caging-grasp tolerance (laser paper, VI)
  double axis_error_deg = -1;  // directed angle between the axes, 0..180; -1: none reported
  int side = -1;  // a lever's reported side (left | right, seen from the camera): 1 right, 0 wrong,
                  // -1 not reported or no camera pose
};

struct HandleResult {
  std::string sensor;  // the camera whose view decides what is visible
  std::vector<HandleObservation> observations;
  int frames = 0;               // scored frames
  int empty_frames = 0;         // frames without a visible handle
  int empty_frames_false = 0;   // ... with at least one predicted handle
  int predictions = 0;          // predicted handles in the scored frames
  int false_predictions = 0;    // predicted handles matching no visible handle
  int frames_without_view = 0;  // frames whose ground truth does not list the camera
};

// Empty `sensor` in the frames (no camera chosen): throws EvalError naming the file.
HandleResult evaluate_handles(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                              const EvalOptions& options);
void merge_handles(HandleResult& into, const HandleResult& from);
nlohmann::json handles_json(const HandleResult& result, const EvalOptions& options);
std::string handles_markdown(const HandleResult& result, const EvalOptions& options);

}  // namespace lintel::groundtruth
