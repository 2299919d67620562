#include "groundtruth/door_eval.hpp"

#include <map>
#include <utility>

#include "groundtruth/geometry.hpp"
#include "groundtruth/report.hpp"

namespace lintel::groundtruth {

namespace {

// Handle error in the door's own axes: vertical (world z), lateral (horizontal, in the leaf
// plane) and depth (along the leaf normal). The caging grasp tolerates the first two
// (laser paper, section VI); depth is taken up by the approach motion.
void handle_errors(DoorObservation& obs, const TruthDoor& door, const Eigen::Vector3d& predicted,
                   const EvalOptions& options) {
  obs.handle_found = true;
  obs.handle_error = predicted - door.handle->position;
  Eigen::Vector3d normal = horizontal(door.normal);
  if (normal.norm() < 1e-9) normal = Eigen::Vector3d::UnitX();
  normal.normalize();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(normal);
  obs.handle_vertical = std::abs(obs.handle_error.z());
  obs.handle_lateral = std::abs(obs.handle_error.dot(lateral));
  obs.handle_depth = std::abs(obs.handle_error.dot(normal));
  obs.handle_within =
      obs.handle_vertical <= options.handle_vertical_tolerance_m + kToleranceSlack &&
      obs.handle_lateral <= options.handle_lateral_tolerance_m + kToleranceSlack;
}

struct Metric {
  const char* name;
  const char* unit;
  double (*value)(const DoorObservation&);  // signed error
  bool handle;                              // needs handle_found
};

const std::vector<Metric>& metrics() {
  static const std::vector<Metric> list = {
      {"width", "m", [](const DoorObservation& o) { return o.width_error; }, false},
      {"height", "m", [](const DoorObservation& o) { return o.height_error; }, false},
      {"centre", "m", [](const DoorObservation& o) { return o.center_error; }, false},
      {"normal", "deg", [](const DoorObservation& o) { return o.normal_error_deg; }, false},
      {"handle x", "m", [](const DoorObservation& o) { return o.handle_error.x(); }, true},
      {"handle y", "m", [](const DoorObservation& o) { return o.handle_error.y(); }, true},
      {"handle z", "m", [](const DoorObservation& o) { return o.handle_error.z(); }, true},
      {"handle lateral", "m", [](const DoorObservation& o) { return o.handle_lateral; }, true},
  };
  return list;
}

struct MetricSummary {
  Summary abs;
  double final = 0;
  bool has_final = false;
};

MetricSummary summarize_metric(const DoorResult& result, const std::string& door, const Metric& m) {
  std::vector<double> values;
  MetricSummary s;
  for (const auto& obs : result.observations) {
    if (obs.door != door || !obs.found || (m.handle && !obs.handle_found)) continue;
    values.push_back(std::abs(m.value(obs)));
    s.final = m.value(obs);
    s.has_final = true;
  }
  s.abs = summarize(values);
  return s;
}

// Viewing-distance bands (sensor to leaf centre) of the per-distance table: the stereo
// poster's working range 0.3-2 m split at 1 m, and beyond it up to 4 m.
struct DistanceBand {
  double from, to;
  const char* name;
};
const std::vector<DistanceBand>& distance_bands() {
  static const std::vector<DistanceBand> bands = {{0.0, 0.3, "< 0.3 m"},
                                                  {0.3, 1.0, "0.3-1 m"},
                                                  {1.0, 2.0, "1-2 m"},
                                                  {2.0, 4.0, "2-4 m"},
                                                  {4.0, 1e9, "> 4 m"}};
  return bands;
}

struct BandSummary {
  int scans = 0, found = 0, with_handle = 0, handle_found = 0, handle_within = 0;
  Summary width, normal, handle;  // absolute errors of found doors / handles
};

BandSummary summarize_band(const DoorResult& result, const DistanceBand& band) {
  BandSummary s;
  std::vector<double> width, normal, handle;
  for (const auto& o : result.observations) {
    if (o.distance_m < band.from || o.distance_m >= band.to) continue;
    ++s.scans;
    s.with_handle += o.has_handle ? 1 : 0;
    s.handle_found += o.handle_found ? 1 : 0;
    s.handle_within += o.handle_within ? 1 : 0;
    if (o.found) {
      ++s.found;
      width.push_back(std::abs(o.width_error));
      normal.push_back(o.normal_error_deg);
    }
    if (o.handle_found) handle.push_back(o.handle_error.norm());
  }
  s.width = summarize(width);
  s.normal = summarize(normal);
  s.handle = summarize(handle);
  return s;
}

}  // namespace

DoorResult evaluate_doors(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                          const EvalOptions& options) {
  const std::string scenario =
      truth.scenario.empty() ? truth.file.parent_path().filename().string() : truth.scenario;
  DoorResult result;
  std::map<std::pair<std::string, std::string>, DoorRow> rows;
  for (const EvalFrame& frame : frames) {
    const auto& doors = frame.results->doors;
    const auto& handles = frame.results->handles;
    result.predictions += static_cast<int>(doors.size());
    std::vector<MatchCandidate> candidates;
    for (std::size_t j = 0; j < truth.doors.size(); ++j) {
      const TruthDoor& gt = truth.doors[j];
      for (std::size_t i = 0; i < doors.size(); ++i) {
        const double distance = (doors[i].center - gt.center).norm();
        if (distance <= options.door_center_tolerance_m + kToleranceSlack &&
            std::abs(doors[i].width - gt.width) <=
                options.door_width_tolerance_m + kToleranceSlack &&
            axis_angle_deg(doors[i].normal, gt.normal) <=
                options.door_normal_tolerance_deg + kToleranceSlack)
          candidates.push_back({static_cast<int>(i), static_cast<int>(j), distance});
      }
    }
    std::vector<int> door_of_truth(truth.doors.size(), -1);
    for (const auto& [p, t] : greedy_match(candidates)) door_of_truth[t] = p;

    // Handles reported on their own stand in for a door's handle (CNN handle pipelines).
    std::vector<MatchCandidate> handle_candidates;
    for (std::size_t j = 0; j < truth.doors.size(); ++j) {
      if (!truth.doors[j].handle) continue;
      for (std::size_t i = 0; i < handles.size(); ++i) {
        const double d = (handles[i].position - truth.doors[j].handle->position).norm();
        if (d <= options.handle_search_radius_m + kToleranceSlack)
          handle_candidates.push_back({static_cast<int>(i), static_cast<int>(j), d});
      }
    }
    std::vector<int> handle_of_truth(truth.doors.size(), -1);
    for (const auto& [p, t] : greedy_match(handle_candidates)) handle_of_truth[t] = p;

    for (std::size_t j = 0; j < truth.doors.size(); ++j) {
      const TruthDoor& gt = truth.doors[j];
      const bool in_view = frame.truth->visibility(gt.id) >= options.min_visible;
      if (!in_view) {
        if (door_of_truth[j] >= 0) door_of_truth[j] = -2;  // matched an out-of-view door: ignored
        continue;
      }
      DoorObservation obs;
      obs.frame = frame.truth->frame;
      obs.door = gt.id;
      obs.state = gt.state;
      obs.distance_m = (gt.center - frame.viewpoint).norm();
      obs.has_handle = gt.handle.has_value();
      if (const auto hits = frame.truth->handle_hits.find(gt.id);
          hits != frame.truth->handle_hits.end())
        obs.handle_hits = hits->second;
      const bool well_hit = obs.has_handle && obs.handle_hits >= options.min_handle_hits;
      if (door_of_truth[j] >= 0) {
        const PredictedDoor& p = doors[door_of_truth[j]];
        obs.found = true;
        obs.width_error = p.width - gt.width;
        obs.height_error = p.height - gt.height;
        obs.center_error = (p.center - gt.center).norm();
        obs.normal_error_deg = axis_angle_deg(p.normal, gt.normal);
        if (gt.handle && p.handle) handle_errors(obs, gt, p.handle->position, options);
      }
      if (gt.handle && !obs.handle_found && handle_of_truth[j] >= 0)
        handle_errors(obs, gt, handles[handle_of_truth[j]].position, options);
      DoorRow& row = rows[{scenario, gt.state}];
      row.scenario = scenario;
      row.state = gt.state;
      for (DoorRow* r : {&row, &result.total}) {
        r->scans += 1;
        r->found += obs.found ? 1 : 0;
        r->with_handle += obs.has_handle ? 1 : 0;
        r->handle_found += obs.handle_found ? 1 : 0;
        r->handle_within += obs.handle_within ? 1 : 0;
        r->hit_handle += well_hit ? 1 : 0;
        r->hit_handle_within += well_hit && obs.handle_within ? 1 : 0;
      }
      result.observations.push_back(obs);
    }
    int matched = 0;
    for (int p : door_of_truth) matched += p != -1 ? 1 : 0;
    result.false_doors += static_cast<int>(doors.size()) - matched;
  }
  for (const auto& [key, row] : rows) result.rows.push_back(row);
  result.total.scenario = "all";
  return result;
}

void merge_doors(DoorResult& into, DoorResult from, const std::string& door_prefix) {
  std::map<std::pair<std::string, std::string>, DoorRow> rows;
  for (const DoorResult* part : std::initializer_list<const DoorResult*>{&into, &from})
    for (const DoorRow& row : part->rows) {
      DoorRow& merged = rows[{row.scenario, row.state}];
      merged.scenario = row.scenario;
      merged.state = row.state;
      merged.scans += row.scans;
      merged.found += row.found;
      merged.with_handle += row.with_handle;
      merged.handle_found += row.handle_found;
      merged.handle_within += row.handle_within;
      merged.hit_handle += row.hit_handle;
      merged.hit_handle_within += row.hit_handle_within;
    }
  into.rows.clear();
  for (const auto& [key, row] : rows) into.rows.push_back(row);
  for (DoorObservation& obs : from.observations) {
    obs.door = door_prefix + obs.door;
    into.observations.push_back(std::move(obs));
  }
  into.total.scans += from.total.scans;
  into.total.found += from.total.found;
  into.total.with_handle += from.total.with_handle;
  into.total.handle_found += from.total.handle_found;
  into.total.handle_within += from.total.handle_within;
  into.total.hit_handle += from.total.hit_handle;
  into.total.hit_handle_within += from.total.hit_handle_within;
  into.total.scenario = "all";
  into.predictions += from.predictions;
  into.false_doors += from.false_doors;
}

nlohmann::json doors_json(const DoorResult& result, const GroundTruth& truth,
                          const EvalOptions& options) {
  nlohmann::json j;
  j["tolerances"] = {{"center_m", options.door_center_tolerance_m},
                     {"width_m", options.door_width_tolerance_m},
                     {"normal_deg", options.door_normal_tolerance_deg},
                     {"handle_vertical_m", options.handle_vertical_tolerance_m},
                     {"handle_lateral_m", options.handle_lateral_tolerance_m},
                     {"handle_search_radius_m", options.handle_search_radius_m},
                     {"min_visible", options.min_visible}};
  auto row_json = [](const DoorRow& r) {
    return nlohmann::json{
        {"scenario", r.scenario},
        {"state", r.state},
        {"scans", r.scans},
        {"door_found", r.found},
        {"door_found_rate", rate(r.found, r.scans)},
        {"with_handle", r.with_handle},
        {"handle_found", r.handle_found},
        {"handle_found_rate", rate(r.handle_found, r.with_handle)},
        {"handle_within_tolerance", r.handle_within},
        {"handle_within_tolerance_rate", rate(r.handle_within, r.with_handle)},
        {"well_hit_handle", r.hit_handle},
        {"well_hit_handle_within_tolerance", r.hit_handle_within},
        {"well_hit_handle_within_tolerance_rate", rate(r.hit_handle_within, r.hit_handle)}};
  };
  j["rows"] = nlohmann::json::array();
  for (const auto& row : result.rows) j["rows"].push_back(row_json(row));
  j["total"] = row_json(result.total);
  j["total"].erase("state");
  j["predictions"] = result.predictions;
  j["false_doors"] = result.false_doors;
  j["errors"] = nlohmann::json::object();
  for (const TruthDoor& door : truth.doors) {
    nlohmann::json e;
    for (const Metric& m : metrics()) {
      const MetricSummary s = summarize_metric(result, door.id, m);
      if (s.abs.count == 0) continue;
      e[m.name] = {{"unit", m.unit},         {"count", s.abs.count},
                   {"mean_abs", s.abs.mean}, {"median_abs", s.abs.median},
                   {"max_abs", s.abs.max},   {"final", s.final}};
    }
    j["errors"][door.id] = e.is_null() ? nlohmann::json::object() : e;
  }
  j["distance_bands"] = nlohmann::json::array();
  for (const DistanceBand& band : distance_bands()) {
    const BandSummary s = summarize_band(result, band);
    if (s.scans == 0) continue;
    auto mean_or_null = [](const Summary& summary) {
      return summary.count > 0 ? nlohmann::json(summary.mean) : nlohmann::json(nullptr);
    };
    j["distance_bands"].push_back({{"band", band.name},
                                   {"from_m", band.from},
                                   {"to_m", band.to},
                                   {"scans", s.scans},
                                   {"door_found", s.found},
                                   {"door_found_rate", rate(s.found, s.scans)},
                                   {"width_error_mean_abs_m", mean_or_null(s.width)},
                                   {"normal_error_mean_deg", mean_or_null(s.normal)},
                                   {"with_handle", s.with_handle},
                                   {"handle_found", s.handle_found},
                                   {"handle_within_tolerance", s.handle_within},
                                   {"handle_position_error_mean_m", mean_or_null(s.handle)}});
  }
  j["observations"] = nlohmann::json::array();
  for (const auto& o : result.observations) {
    nlohmann::json r{{"frame", o.frame},
                     {"door", o.door},
                     {"state", o.state},
                     {"distance_m", o.distance_m},
                     {"found", o.found},
                     {"has_handle", o.has_handle},
                     {"handle_found", o.handle_found},
                     {"handle_within_tolerance", o.handle_within}};
    if (o.handle_hits >= 0) r["handle_hits"] = o.handle_hits;
    if (o.found) {
      r["width_error_m"] = o.width_error;
      r["height_error_m"] = o.height_error;
      r["center_error_m"] = o.center_error;
      r["normal_error_deg"] = o.normal_error_deg;
    }
    if (o.handle_found) {
      r["handle_error_m"] = {o.handle_error.x(), o.handle_error.y(), o.handle_error.z()};
      r["handle_vertical_m"] = o.handle_vertical;
      r["handle_lateral_m"] = o.handle_lateral;
      r["handle_depth_m"] = o.handle_depth;
    }
    j["observations"].push_back(r);
  }
  return j;
}

std::string doors_markdown(const DoorResult& result, const GroundTruth& truth,
                           const EvalOptions& options) {
  std::string out = "## Doors and handles (laser paper, section VI)\n\n";
  out += "Door found: leaf centre within " + fixed(options.door_center_tolerance_m, 2) +
         " m, width within " + fixed(options.door_width_tolerance_m, 2) + " m, normal within " +
         fixed(options.door_normal_tolerance_deg, 0) +
         "°. Handle within tolerance (caging grasp): ";
  out += "vertical error <= " + fixed(100 * options.handle_vertical_tolerance_m, 1) +
         " cm and lateral error <= " + fixed(100 * options.handle_lateral_tolerance_m, 1) +
         " cm. Percentages of handles are of the scans whose door has a handle; the last two "
         "columns count only scans whose handle got at least " +
         std::to_string(options.min_handle_hits) +
         " sensor returns (`handle_hits` in groundtruth.json; the simulator counts laser "
         "returns), as the laser paper's target does (section VII).\n\n";
  if (result.predictions == 0)
    out += "_The results hold no door predictions (the pipeline may not produce doors)._\n\n";
  const std::string hits = "≥ " + std::to_string(options.min_handle_hits) + " hits";
  MarkdownTable table({"Scenario", "Door state", "Scans", "Door found #", "Door found %",
                       "With handle", "Handle found #", "Handle found %", "Within tolerance #",
                       "Within tolerance %", "Handle " + hits,
                       "Within tolerance (" + hits + ") %"});
  auto add = [&](const DoorRow& r, const std::string& scenario) {
    table.row({scenario, r.state, std::to_string(r.scans), std::to_string(r.found),
               percent(r.found, r.scans), std::to_string(r.with_handle),
               std::to_string(r.handle_found), percent(r.handle_found, r.with_handle),
               std::to_string(r.handle_within), percent(r.handle_within, r.with_handle),
               std::to_string(r.hit_handle), percent(r.hit_handle_within, r.hit_handle)});
  };
  for (const auto& row : result.rows) add(row, row.scenario);
  add(result.total, "**all**");
  out += table.str() + "\n";
  out += std::to_string(result.false_doors) + " of " + std::to_string(result.predictions) +
         " door predictions matched no door in view.\n\n";

  out += "## Doors by viewing distance\n\n";
  out +=
      "Scans binned by the distance from the sensor to the leaf centre; errors are mean "
      "absolute errors of the found doors (width, normal) and of the found handles (position, "
      "3D distance to the true grasp point); `–` when nothing was found.\n\n";
  MarkdownTable bands({"Distance", "Scans", "Door found %", "Width error (m)", "Normal error (deg)",
                       "Handle found %", "Handle within tolerance %", "Handle position error (m)"});
  for (const DistanceBand& band : distance_bands()) {
    const BandSummary s = summarize_band(result, band);
    if (s.scans == 0) continue;
    auto mean = [](const Summary& summary, int digits) {
      return summary.count > 0 ? fixed(summary.mean, digits) : std::string("–");
    };
    bands.row({band.name, std::to_string(s.scans), percent(s.found, s.scans), mean(s.width, 3),
               mean(s.normal, 1), percent(s.handle_found, s.with_handle),
               percent(s.handle_within, s.with_handle), mean(s.handle, 3)});
  }
  out += bands.str() + "\n";

  out += "## Door state over frames (Kalman thesis, chapter 3)\n\n";
  out +=
      "Absolute errors of the matched door in the frames where it was found; *final* is the "
      "signed error (prediction − truth) in the last such frame.\n\n";
  for (const TruthDoor& door : truth.doors) {
    MarkdownTable errors({"Error", "Unit", "Frames", "Mean", "Median", "Max", "Final"});
    for (const Metric& m : metrics()) {
      const MetricSummary s = summarize_metric(result, door.id, m);
      if (s.abs.count == 0) continue;
      const int digits = std::string(m.unit) == "deg" ? 1 : 3;
      errors.row({m.name, m.unit, std::to_string(s.abs.count), fixed(s.abs.mean, digits),
                  fixed(s.abs.median, digits), fixed(s.abs.max, digits), fixed(s.final, digits)});
    }
    out += "### " + door.id + " (" + door.state + ")\n\n";
    out += errors.empty() ? std::string("Never found.\n\n") : errors.str() + "\n";
  }
  return out;
}

}  // namespace lintel::groundtruth
