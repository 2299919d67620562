// `lintel eval`: scores results JSON Lines (docs/formats.md, "Results") against ground truth
// with the metrics of the papers the pipelines implement (docs/evaluation.md):
//   doorways   TP / FP rates per configuration, offset angle and distance (wheelchair paper, Table
//   I) doors      door found, handle found, handle within the caging-grasp tolerance
//              (laser paper, section VI)
//   door state width, height, centre, normal and handle errors over frames (Kalman thesis, ch. 3)
//   tracking   one tracked target door over frames: errors, convergence, target switches,
//              re-projection strategies compared (Kalman thesis, 3.5.2, 3.5.3, 3.7.2)
//   boxes      per-class precision, recall, F1 at IoU >= 0.5 (Kalman thesis, section 3.3.2)
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace lintel::groundtruth {

// Every problem with the inputs: names the file, and the line for JSONL / JSON problems.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EvalOptions {
  std::string report_dir;      // empty: no files; else report.md, report.json and *.svg there
  double iou_threshold = 0.5;  // 2D boxes (thesis 3.3.2, mAP@0.5)
  double box_min_score = 0;    // boxes below it count for AP only, not for P / R / F1

  // Doorways (wheelchair paper, section IV: "centre roughly midway between the two vertical
  // edges"): floor-plane distance of the centres, and angle between the normals (sign ignored).
  double doorway_center_tolerance_m = 0.3;
  double doorway_normal_tolerance_deg = 30;
  // Doors (laser paper, section VI, door found): leaf centre distance, |width error|, normals.
  double door_center_tolerance_m = 0.25;
  double door_width_tolerance_m = 0.15;
  double door_normal_tolerance_deg = 30;
  // Handles: caging grasp of the PR2 gripper (laser paper, section VI).
  double handle_vertical_tolerance_m = 0.03;
  double handle_lateral_tolerance_m = 0.035;
  // A handle reported on its own (results `handles`) counts for a ground-truth handle this close.
  double handle_search_radius_m = 0.3;
  // Handles in view (metric "handles"): a reported handle this close to a visible handle's
  // grasp point finds it (about a lever's half length: the prediction is on the handle).
  double handle_match_radius_m = 0.10;
  // Handles hit by fewer sensor returns are left out of the "well hit" columns (laser paper,
  // section VII: ~10 returns are needed to find a handle).
  int min_handle_hits = 10;
  // An object counts in a frame when frames[].visible says at least this fraction is in view.
  double min_visible = 0.5;
  // Table I bins: offset angles rounded to multiples of this, distances in bins this wide.
  double offset_bin_deg = 15;
  double distance_bin_m = 0.5;
  // Sensor whose pose gives viewing distance and angle; empty: the sensor whose files the
  // results' `source` names, else the first of cloud, depth, color, left, right.
  std::string sensor;
  // Sections to score: any of "doorways", "doors", "boxes", "tracking", "handles"; empty: every
  // section the ground truth has objects for (a doorway pipeline run on a scene with doors need
  // not print an all-zero doors table), except "tracking" and "handles", scored only when named.
  std::vector<std::string> metrics;
  bool wants(const std::string& section) const;
  // Tracking: the ground-truth door id the tracker follows; empty: the door nearest the first
  // predicted door centre. The handle is also averaged over the last `track_last_frames`
  // frames that have a handle estimate.
  std::string track_target;
  int track_last_frames = 10;
};

struct EvalResult {
  std::string markdown;               // the papers' own tables for this run
  nlohmann::json json;                // the same numbers for machines
  std::vector<std::string> warnings;  // failed frames, frames without results, ...
};

// gt: a dataset folder containing groundtruth.json (+ frames.csv), a dataset folder with
// YOLO labels in labels/ (what convert_image_folder writes), or a folder of images with YOLO
// label files (flat, or the DoorDetect layout images/ + labels/ + classes.txt).
// pred: results JSON Lines. Throws EvalError.
EvalResult evaluate(const std::string& gt, const std::string& pred, const EvalOptions& options);

// One ground truth with the results of a pipeline run on it.
struct EvalRun {
  EvalRun(std::string gt_path, std::string pred_path, std::string run_label = "")
      : gt(std::move(gt_path)), pred(std::move(pred_path)), label(std::move(run_label)) {}
  std::string gt;
  std::string pred;
  std::string label;  // e.g. a re-projection strategy; see evaluate(runs) below
};

// Several runs (e.g. every scenario of a paper's grid) scored as one set of tables: rows per
// scenario and totals over all. Each ground truth must hold a groundtruth.json; door ids in
// the per-door sections are prefixed with the scenario. One run: the same as above.
// Labelled runs (every run has a label, e.g. conservative=a.jsonl, bold=b.jsonl on one
// dataset): the tracking metric per run and one comparison table, a row per label (thesis
// Fig. 3.24).
EvalResult evaluate(const std::vector<EvalRun>& runs, const EvalOptions& options);

}  // namespace lintel::groundtruth
