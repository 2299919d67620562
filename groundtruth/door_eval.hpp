// Doors and handles:
//  - laser paper, section VI: per scenario and door state, the scans, the share of scans in
//    which the door was found, its handle found, and the handle within the caging-grasp
//    tolerance of the PR2 gripper (vertical <= 3 cm, lateral <= 3.5 cm);
//  - Kalman thesis, chapter 3 (Figs. 3.17-3.19, 3.26): per frame and final errors of the
//    matched door's width, height, centre and normal, and of its handle along x, y, z (world).
// Definitions and tolerances: docs/evaluation.md, "Doors and handles".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "groundtruth/eval.hpp"
#include "groundtruth/eval_frame.hpp"

namespace lintel::groundtruth {

struct DoorObservation {
  std::int64_t frame = 0;
  std::string door, state;
  double distance_m = 0;  // sensor origin to the leaf centre
  bool found = false;
  bool has_handle = false, handle_found = false, handle_within = false;
  int handle_hits = -1;  // sensor returns on the handle (groundtruth.json), -1 when not given
  // Errors, prediction minus truth; valid when found (handle_* when handle_found).
  double width_error = 0, height_error = 0, center_error = 0, normal_error_deg = 0;
  Eigen::Vector3d handle_error = Eigen::Vector3d::Zero();            // world x, y, z
  double handle_vertical = 0, handle_lateral = 0, handle_depth = 0;  // absolute, door axes
};

struct DoorRow {
  std::string scenario, state;
  int scans = 0, found = 0, with_handle = 0, handle_found = 0, handle_within = 0;
  // Scans whose handle got >= min_handle_hits returns, and those with the handle within
  // tolerance (laser paper, section VII: a handle hit by too few returns cannot be found).
  int hit_handle = 0, hit_handle_within = 0;
};

struct DoorResult {
  std::vector<DoorObservation> observations;
  std::vector<DoorRow> rows;  // per scenario and door state
  DoorRow total;
  int predictions = 0;  // door predictions in the scored frames
  int false_doors = 0;  // door predictions matching no door in view
};

DoorResult evaluate_doors(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                          const EvalOptions& options);
// Adds another dataset's result (several scenarios scored as one table); `door_prefix` is put
// before the door ids of `from` so doors of different datasets stay apart.
void merge_doors(DoorResult& into, DoorResult from, const std::string& door_prefix);
nlohmann::json doors_json(const DoorResult& result, const GroundTruth& truth,
                          const EvalOptions& options);
std::string doors_markdown(const DoorResult& result, const GroundTruth& truth,
                           const EvalOptions& options);

}  // namespace lintel::groundtruth
