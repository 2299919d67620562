// Tracking metric (`lintel eval --metrics tracking`): one tracked target door over frames, as
// the Kalman thesis scores its tracker (chapter 3):
//  - per frame with a predicted target (results doors[0], world frame): width and height
//    errors (signed), centre distance, normal angle, and the handle error in the ground-truth
//    door's own axes, lateral (along the width), vertical and along the normal, plus 3D
//    (sections 3.5.2, 3.5.3, Figs. 3.17-3.19);
//  - the ground-truth door the estimate is nearest to: frames nearer another door than the
//    target are target switches (the interfering-door scenario: never allowed);
//  - summaries over frames, the final estimate, the handle over the last N frames, errors at
//    the 1st, 5th, 10th, 20th, ... frame with a target (convergence), and the thesis targets
//    (handle <= 2 cm per axis, width / height <= 5 cm);
//  - with the tracker's `track` extension: frames by status and the mean IoU of the selected
//    box with the re-projected validation box; several labelled runs give the re-projection
//    strategies table of section 3.7.2 (Fig. 3.24).
// Works on any door detector's results (no `track`): doors[0] is then taken as the target.
// Definitions: docs/evaluation.md, "Tracking".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundtruth/eval.hpp"
#include "groundtruth/eval_frame.hpp"
#include "groundtruth/report_plots.hpp"

namespace lintel::groundtruth {

// Thesis targets (section 3.5.3 for the handle; issue targets for the door size).
inline constexpr double kTrackHandleTargetM = 0.02;  // per axis
inline constexpr double kTrackSizeTargetM = 0.05;    // width and height
inline constexpr double kTrackHandleJumpM = 0.05;    // frame-to-frame handle move, static door

struct TrackFrame {
  std::int64_t frame = 0;
  bool has_target = false;  // the results line has doors[0]
  std::string status;       // track.status; empty without the extension
  std::optional<double> iou;
  std::optional<std::int64_t> measurements;
  std::string nearest;  // ground-truth door nearest the predicted centre
  double nearest_distance_m = 0;
  bool switched = false;  // nearest is not the target
  // Prediction minus truth (valid when has_target); centre and normal are magnitudes.
  double width_error = 0, height_error = 0, center_error = 0, normal_error_deg = 0;
  bool has_handle = false;  // predicted handle and a ground-truth handle to compare with
  Eigen::Vector3d handle_error = Eigen::Vector3d::Zero();  // lateral, vertical, normal (signed)
  double handle_error_3d = 0;
  Eigen::Vector3d handle_world = Eigen::Vector3d::Zero();  // the predicted handle (has_handle)
};

struct TrackResult {
  std::string label;     // run label in comparisons, else empty
  std::string scenario;  // groundtruth.json scenario
  std::string target;    // ground-truth door id
  std::string target_reason;
  bool target_has_handle = false;
  std::vector<TrackFrame> frames;  // every scored frame, in results order
  int with_target = 0, switches = 0, with_track = 0;
  std::map<std::string, int> statuses;  // track.status -> frames
  std::string strategy;                 // track.strategy of the last frame that gives one
  int last_frames = 10;                 // EvalOptions::track_last_frames

  int updated() const;  // frames with status init or updated (a measurement went in)
  const TrackFrame* last_target() const;  // the final estimate; nullptr when none
  const TrackFrame* last_handle() const;  // the last frame with a handle error
  // Mean |handle error| per axis over the last `last_frames` frames with a handle error;
  // `count` gets how many there were (0: NaN).
  Eigen::Vector3d recent_handle_abs(int& count) const;
  double mean_iou(int& count) const;  // over frames whose track gives an IoU
  // Largest move of the predicted handle between consecutive frames that both have one (a
  // static door's handle should not jump: the close-range target is <= 5 cm); NaN: fewer than
  // two such frames. `frame` gets the later frame of that pair.
  double max_handle_jump(std::int64_t& frame) const;
};

// One error column: signed value of a frame, whether it needs a handle, and the target.
struct TrackMetric {
  const char* key;   // JSON key, e.g. handle_lateral_m
  const char* name;  // table header
  double (*value)(const TrackFrame&);
  bool handle;
  double target;  // NaN: none
};
const std::vector<TrackMetric>& track_metrics();

// Throws EvalError when options.track_target names no ground-truth door. results_file names
// the results in warnings about malformed `track` fields.
TrackResult evaluate_tracking(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                              const EvalOptions& options, const std::string& results_file,
                              std::vector<std::string>& warnings);

nlohmann::json tracking_json(const TrackResult& result);
std::string tracking_markdown(const TrackResult& result);
void add_tracking_plots(const TrackResult& result, std::vector<NamedPlot>& plots);

// Re-projection strategies (thesis Fig. 3.24): one row per labelled run.
nlohmann::json tracking_comparison_json(const std::vector<TrackResult>& runs);
std::string tracking_comparison_markdown(const std::vector<TrackResult>& runs);

}  // namespace lintel::groundtruth
