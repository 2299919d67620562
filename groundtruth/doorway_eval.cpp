#include "groundtruth/doorway_eval.hpp"

#include <cmath>
#include <map>
#include <tuple>

#include "groundtruth/geometry.hpp"
#include "groundtruth/report.hpp"

namespace lintel::groundtruth {

namespace {

// What a ground-truth doorway is in one frame. Wheelchair paper, section IV: the system looks
// for *open* doorways; Table I's "two single doors (one closed)" counts 15 observations for
// two doorways over 15 frames, so a closed door's opening is not an observation, and finding
// it is a false positive (section V: "a closed door ... set back ... may initially be detected
// as a doorway ... false positive").
enum class Role {
  Counted,  // passable (empty opening or open door) and in view: a TP opportunity
  Closed,   // closed door in view: a detection here is a false positive
  Ignored,  // ajar door, or too little in view: a detection here is neither TP nor FP
};

Role role_of(const GroundTruth& truth, const TruthDoorway& doorway, const TruthFrame& frame,
             const EvalOptions& options) {
  const bool in_view = frame.visibility(doorway.id) >= options.min_visible;
  if (!in_view) return Role::Ignored;
  if (doorway.door.empty()) return Role::Counted;
  const TruthDoor* door = truth.find_door(doorway.door);
  if (door->state == "open") return Role::Counted;
  if (door->state == "closed") return Role::Closed;
  return Role::Ignored;
}

using RowKey = std::tuple<std::string, int, int>;

DoorwayRow& row_for(std::map<RowKey, DoorwayRow>& rows, const std::string& configuration,
                    int offset_bin, int distance_bin) {
  DoorwayRow& row = rows[{configuration, offset_bin, distance_bin}];
  row.configuration = configuration;
  row.offset_bin = offset_bin;
  row.distance_bin = distance_bin;
  return row;
}

std::vector<DoorwayRow> values(const std::map<RowKey, DoorwayRow>& rows) {
  std::vector<DoorwayRow> out;
  for (const auto& [key, row] : rows) out.push_back(row);
  return out;
}

std::string offset_label(const DoorwayRow& row, const EvalOptions& options) {
  return row.offset_bin < 0 ? "–" : fixed(row.offset_bin * options.offset_bin_deg, 0);
}

std::string distance_label(const DoorwayRow& row, const EvalOptions& options) {
  if (row.distance_bin < 0) return "–";
  return fixed(row.distance_bin * options.distance_bin_m, 1) + "–" +
         fixed((row.distance_bin + 1) * options.distance_bin_m, 1);
}

nlohmann::json row_json(const DoorwayRow& row, const EvalOptions& options) {
  nlohmann::json j;
  j["configuration"] = row.configuration;
  if (row.offset_bin >= 0) {
    j["offset_deg"] = row.offset_bin * options.offset_bin_deg;
    j["distance_m"] = {row.distance_bin * options.distance_bin_m,
                       (row.distance_bin + 1) * options.distance_bin_m};
  } else {
    j["offset_deg"] = nullptr;
    j["distance_m"] = nullptr;
  }
  j["observations"] = row.observations;
  j["true_positives"] = row.true_positives;
  j["true_positive_rate"] = rate(row.true_positives, row.observations);
  j["false_positives"] = row.false_positives;
  j["false_positive_rate"] = rate(row.false_positives, row.observations);
  return j;
}

}  // namespace

DoorwayResult evaluate_doorways(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                                const EvalOptions& options) {
  const std::string configuration =
      truth.scenario.empty() ? truth.file.parent_path().filename().string() : truth.scenario;
  std::map<RowKey, DoorwayRow> rows;
  DoorwayResult result;
  const double max_angle = options.doorway_normal_tolerance_deg;
  for (const EvalFrame& frame : frames) {
    const auto& predicted = frame.results->doorways;
    result.predictions += static_cast<int>(predicted.size());
    std::vector<Role> roles;
    std::vector<MatchCandidate> candidates;
    for (std::size_t j = 0; j < truth.doorways.size(); ++j) {
      const TruthDoorway& gt = truth.doorways[j];
      roles.push_back(role_of(truth, gt, *frame.truth, options));
      for (std::size_t i = 0; i < predicted.size(); ++i) {
        const double distance = horizontal(predicted[i].center - gt.center).norm();
        if (distance <= options.doorway_center_tolerance_m + kToleranceSlack &&
            axis_angle_deg(predicted[i].normal, gt.normal) <= max_angle + kToleranceSlack)
          candidates.push_back({static_cast<int>(i), static_cast<int>(j), distance});
      }
    }
    std::vector<int> match_of_prediction(predicted.size(), -1);
    for (const auto& [p, t] : greedy_match(candidates)) match_of_prediction[p] = t;

    // Observations of this frame, with their Table I bins.
    std::vector<std::size_t> frame_observations;
    for (std::size_t j = 0; j < truth.doorways.size(); ++j) {
      if (roles[j] != Role::Counted) continue;
      const TruthDoorway& gt = truth.doorways[j];
      DoorwayObservation obs;
      obs.frame = frame.truth->frame;
      obs.doorway = gt.id;
      const Eigen::Vector3d sight = horizontal(gt.center - frame.viewpoint);
      obs.distance_m = sight.norm();
      obs.offset_deg = axis_angle_deg(sight, horizontal(gt.normal));
      for (int t : match_of_prediction) obs.found = obs.found || t == static_cast<int>(j);
      frame_observations.push_back(result.observations.size());
      result.observations.push_back(obs);
    }
    auto bins = [&](const DoorwayObservation& obs) {
      return std::pair<int, int>{
          static_cast<int>(std::lround(obs.offset_deg / options.offset_bin_deg)),
          static_cast<int>(std::floor(obs.distance_m / options.distance_bin_m))};
    };
    for (std::size_t k : frame_observations) {
      const DoorwayObservation& obs = result.observations[k];
      const auto [ob, db] = bins(obs);
      for (DoorwayRow* row : {&row_for(rows, configuration, ob, db), &result.total}) {
        row->observations += 1;
        row->true_positives += obs.found ? 1 : 0;
      }
    }
    // False positives go to the bin of the nearest passable doorway in view (the paper's
    // experiments had one viewpoint per row); frames without one get their own row.
    int false_positives = 0;
    for (int t : match_of_prediction) {
      if (t < 0) ++false_positives;
      if (t >= 0 && roles[t] == Role::Closed) {
        ++false_positives;
        ++result.closed_door_positives;
      }
    }
    if (false_positives == 0) continue;
    int ob = -1, db = -1;
    double nearest = INFINITY;
    for (std::size_t k : frame_observations) {
      if (result.observations[k].distance_m < nearest) {
        nearest = result.observations[k].distance_m;
        std::tie(ob, db) = bins(result.observations[k]);
      }
    }
    row_for(rows, configuration, ob, db).false_positives += false_positives;
    result.total.false_positives += false_positives;
  }
  result.total.configuration = "all";
  result.by_configuration = values(rows);
  summarize_doorway_bins(result);
  return result;
}

void summarize_doorway_bins(DoorwayResult& result) {
  std::map<RowKey, DoorwayRow> by_offset, by_distance;
  for (const DoorwayRow& row : result.by_configuration) {
    for (auto [map, ob, db] :
         {std::tuple{&by_offset, row.offset_bin, row.offset_bin < 0 ? -1 : 0},
          std::tuple{&by_distance, row.distance_bin < 0 ? -1 : 0, row.distance_bin}}) {
      DoorwayRow& merged = row_for(*map, "all", ob, db);
      merged.observations += row.observations;
      merged.true_positives += row.true_positives;
      merged.false_positives += row.false_positives;
    }
  }
  result.by_offset = values(by_offset);
  result.by_distance = values(by_distance);
}

void merge_doorways(DoorwayResult& into, const DoorwayResult& from) {
  std::map<RowKey, DoorwayRow> rows;
  for (const DoorwayResult* part : std::initializer_list<const DoorwayResult*>{&into, &from})
    for (const DoorwayRow& row : part->by_configuration) {
      DoorwayRow& merged = row_for(rows, row.configuration, row.offset_bin, row.distance_bin);
      merged.observations += row.observations;
      merged.true_positives += row.true_positives;
      merged.false_positives += row.false_positives;
    }
  into.by_configuration = values(rows);
  into.observations.insert(into.observations.end(), from.observations.begin(),
                           from.observations.end());
  into.total.observations += from.total.observations;
  into.total.true_positives += from.total.true_positives;
  into.total.false_positives += from.total.false_positives;
  into.total.configuration = "all";
  into.predictions += from.predictions;
  into.closed_door_positives += from.closed_door_positives;
  summarize_doorway_bins(into);
}

nlohmann::json doorways_json(const DoorwayResult& result, const EvalOptions& options) {
  nlohmann::json j;
  j["tolerances"] = {{"center_m", options.doorway_center_tolerance_m},
                     {"normal_deg", options.doorway_normal_tolerance_deg},
                     {"min_visible", options.min_visible}};
  for (const auto& row : result.by_configuration)
    j["by_configuration"].push_back(row_json(row, options));
  for (const auto& row : result.by_offset) {
    nlohmann::json r = row_json(row, options);
    r.erase("distance_m");
    j["by_offset"].push_back(r);
  }
  for (const auto& row : result.by_distance) {
    nlohmann::json r = row_json(row, options);
    r.erase("offset_deg");
    j["by_distance"].push_back(r);
  }
  j["total"] = row_json(result.total, options);
  j["total"].erase("offset_deg");
  j["total"].erase("distance_m");
  j["predictions"] = result.predictions;
  j["closed_door_false_positives"] = result.closed_door_positives;
  for (const auto& obs : result.observations)
    j["observations"].push_back({{"frame", obs.frame},
                                 {"doorway", obs.doorway},
                                 {"offset_deg", obs.offset_deg},
                                 {"distance_m", obs.distance_m},
                                 {"found", obs.found}});
  for (const char* key : {"by_configuration", "by_offset", "by_distance", "observations"})
    if (!j.contains(key)) j[key] = nlohmann::json::array();
  return j;
}

std::string doorways_markdown(const DoorwayResult& result, const EvalOptions& options) {
  std::string out = "## Doorways (wheelchair paper, Table I)\n\n";
  out += "A doorway is found when a predicted doorway's floor centre is within " +
         fixed(options.doorway_center_tolerance_m, 2) + " m and its normal within " +
         fixed(options.doorway_normal_tolerance_deg, 0) +
         "° of a passable doorway (empty opening or open door) with at least " +
         fixed(100 * options.min_visible, 0) +
         "% in view. Rates are per doorway observation (frames × doorways in view), as in the "
         "paper.\n\n";
  if (result.predictions == 0)
    out += "_The results hold no doorway predictions (the pipeline may not produce doorways)._\n\n";
  MarkdownTable table({"Door Type", "Offset Angle (°)", "Distance (m)", "Number of Doors", "TP #",
                       "TP %", "FP #", "FP %"});
  auto add = [&](MarkdownTable& t, const DoorwayRow& row, bool with_bins) {
    std::vector<std::string> cells{row.configuration};
    if (with_bins) {
      cells.push_back(offset_label(row, options));
      cells.push_back(distance_label(row, options));
    }
    for (const std::string& cell :
         {std::to_string(row.observations), std::to_string(row.true_positives),
          percent(row.true_positives, row.observations), std::to_string(row.false_positives),
          percent(row.false_positives, row.observations)})
      cells.push_back(cell);
    t.row(cells);
  };
  for (const auto& row : result.by_configuration) add(table, row, true);
  DoorwayRow total = result.total;
  total.configuration = "**all**";
  std::vector<std::string> cells{total.configuration,
                                 "",
                                 "",
                                 std::to_string(total.observations),
                                 std::to_string(total.true_positives),
                                 percent(total.true_positives, total.observations),
                                 std::to_string(total.false_positives),
                                 percent(total.false_positives, total.observations)};
  table.row(cells);
  out += table.str() + "\n";
  MarkdownTable offsets({"Offset Angle (°)", "Number of Doors", "TP #", "TP %", "FP #", "FP %"});
  for (auto row : result.by_offset) {
    row.configuration = offset_label(row, options);
    add(offsets, row, false);
  }
  MarkdownTable distances({"Distance (m)", "Number of Doors", "TP #", "TP %", "FP #", "FP %"});
  for (auto row : result.by_distance) {
    row.configuration = distance_label(row, options);
    add(distances, row, false);
  }
  out += "By offset angle:\n\n" + offsets.str() + "\nBy distance:\n\n" + distances.str() + "\n";
  if (result.closed_door_positives > 0)
    out += std::to_string(result.closed_door_positives) +
           " false positive(s) lie on the opening of a closed door.\n\n";
  return out;
}

}  // namespace lintel::groundtruth
