// Open-doorway detection rates as in the wheelchair paper (Table I): per configuration, offset
// angle and distance, the number of doorway observations (frames x passable doorways in view),
// true positives and false positives, each also as a percentage of the observations.
// Definitions and tolerances: docs/evaluation.md, "Doorways".
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "groundtruth/eval.hpp"
#include "groundtruth/eval_frame.hpp"

namespace lintel::groundtruth {

struct DoorwayObservation {
  std::int64_t frame = 0;
  std::string doorway;
  double offset_deg = 0;  // angle between the doorway normal and the line of sight, on the floor
  double distance_m = 0;  // floor distance from the sensor to the doorway centre
  bool found = false;
};

struct DoorwayRow {
  std::string configuration;
  int offset_bin = -1;    // offset = offset_bin * offset_bin_deg; -1: no passable doorway in view
  int distance_bin = -1;  // distance in [bin, bin + 1) * distance_bin_m; -1: as above
  int observations = 0, true_positives = 0, false_positives = 0;
};

struct DoorwayResult {
  std::vector<DoorwayObservation> observations;
  std::vector<DoorwayRow> by_configuration, by_offset, by_distance;
  DoorwayRow total;
  int predictions = 0;            // doorway predictions in the scored frames
  int closed_door_positives = 0;  // false positives that sit on a closed door's opening
};

DoorwayResult evaluate_doorways(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                                const EvalOptions& options);
// Recomputes by_offset and by_distance from by_configuration.
void summarize_doorway_bins(DoorwayResult& result);
// Adds another dataset's result (several scenarios scored as one Table I).
void merge_doorways(DoorwayResult& into, const DoorwayResult& from);
nlohmann::json doorways_json(const DoorwayResult& result, const EvalOptions& options);
std::string doorways_markdown(const DoorwayResult& result, const EvalOptions& options);

}  // namespace lintel::groundtruth
