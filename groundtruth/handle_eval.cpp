#include "groundtruth/handle_eval.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "groundtruth/geometry.hpp"
#include "groundtruth/report.hpp"

namespace lintel::groundtruth {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// Directed angle between two directions, 0..180 deg: a lever's axis points from the spindle
// to its free end, so a lever reported the wrong way round is 180 deg off.
double direction_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double na = a.norm(), nb = b.norm();
  if (na < 1e-12 || nb < 1e-12) return std::nan("");
  return std::acos(std::clamp(a.dot(b) / (na * nb), -1.0, 1.0)) * kRadToDeg;
}

// Every handle the frame's results report: `handles`, then each door's handle.
std::vector<PredictedHandle> reported_handles(const PredictedFrame& results) {
  std::vector<PredictedHandle> all = results.handles;
  for (const PredictedDoor& d : results.doors)
    if (d.handle) all.push_back(*d.handle);
  return all;
}

// Caging grasp of the laser paper (section VI): vertical and lateral error, in the door's axes.
bool within_caging(const Eigen::Vector3d& error, const Eigen::Vector3d& door_normal,
                   const EvalOptions& options) {
  Eigen::Vector3d normal = horizontal(door_normal);
  if (normal.norm() < 1e-9) normal = Eigen::Vector3d::UnitX();
  normal.normalize();
  const Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(normal);
  return std::abs(error.z()) <= options.handle_vertical_tolerance_m + kToleranceSlack &&
         std::abs(error.dot(lateral)) <= options.handle_lateral_tolerance_m + kToleranceSlack;
}

struct Band {
  double from, to;
  const char* name;
};
// The working range 0.3-2 m split at 1 m (the handle paper works at arm's length).
const std::vector<Band>& bands() {
  static const std::vector<Band> list = {{0.0, 0.3, "< 0.3 m"},
                                         {0.3, 1.0, "0.3-1 m"},
                                         {1.0, 2.0, "1-2 m"},
                                         {2.0, 1e9, "> 2 m"},
                                         {0.0, 1e9, "all"}};
  return list;
}

struct BandRow {
  int handles = 0, found = 0, within = 0, sided = 0, side_right = 0;
  Summary error, lever_axis, knob_axis;
};

BandRow summarize_band(const HandleResult& result, const Band& band, const std::string& type) {
  BandRow row;
  std::vector<double> error, lever, knob;
  for (const HandleObservation& o : result.observations) {
    if (o.distance_m < band.from || o.distance_m >= band.to) continue;
    if (!type.empty() && o.type != type) continue;
    ++row.handles;
    if (!o.found) continue;
    ++row.found;
    row.within += o.within ? 1 : 0;
    row.sided += o.side >= 0 ? 1 : 0;
    row.side_right += o.side == 1 ? 1 : 0;
    error.push_back(o.error_m);
    if (o.axis_error_deg >= 0) (o.type == "knob" ? knob : lever).push_back(o.axis_error_deg);
  }
  row.error = summarize(error);
  row.lever_axis = summarize(lever);
  row.knob_axis = summarize(knob);
  return row;
}

}  // namespace

HandleResult evaluate_handles(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                              const EvalOptions& options) {
  HandleResult result;
  for (const EvalFrame& frame : frames) {
    if (frame.sensor.empty())
      throw EvalError(truth.file.string() +
                      ": handles in view need a camera's pose (frames[].sensors); none is given");
    result.sensor = frame.sensor;
    const auto view = frame.truth->handles_in_view.find(frame.sensor);
    if (view == frame.truth->handles_in_view.end()) {
      ++result.frames_without_view;
      continue;
    }
    ++result.frames;
    const std::vector<PredictedHandle> predicted =
        frame.results->error ? std::vector<PredictedHandle>{} : reported_handles(*frame.results);
    result.predictions += static_cast<int>(predicted.size());
    std::vector<const TruthDoor*> visible;
    for (const std::string& id : view->second) {
      const TruthDoor* door = truth.find_door(id);
      if (door == nullptr || !door->handle)
        throw EvalError(truth.file.string() + ": frame " + std::to_string(frame.truth->frame) +
                        ": handles_in_view names '" + id + "', which is no door with a handle");
      visible.push_back(door);
    }
    if (visible.empty()) {
      ++result.empty_frames;
      result.empty_frames_false += predicted.empty() ? 0 : 1;
      result.false_predictions += static_cast<int>(predicted.size());
      continue;
    }
    std::vector<MatchCandidate> candidates;
    for (std::size_t j = 0; j < visible.size(); ++j)
      for (std::size_t i = 0; i < predicted.size(); ++i) {
        const double d = (predicted[i].position - visible[j]->handle->position).norm();
        if (d <= options.handle_match_radius_m + kToleranceSlack)
          candidates.push_back({static_cast<int>(i), static_cast<int>(j), d});
      }
    const auto matches = greedy_match(candidates);
    const auto camera = frame.truth->T_world_sensor.find(frame.sensor);  // for a lever's side
    std::vector<HandleObservation> seen(visible.size());
    for (std::size_t j = 0; j < visible.size(); ++j) {
      seen[j].frame = frame.truth->frame;
      seen[j].door = visible[j]->id;
      seen[j].type = visible[j]->handle->type;
      seen[j].distance_m = (visible[j]->handle->position - frame.viewpoint).norm();
    }
    for (const auto& [i, j] : matches) {
      const PredictedHandle& p = predicted[static_cast<std::size_t>(i)];
      const TruthHandle& h = *visible[static_cast<std::size_t>(j)]->handle;
      HandleObservation& o = seen[static_cast<std::size_t>(j)];
      o.found = true;
      o.error_m = (p.position - h.position).norm();
      const double angle = direction_angle_deg(p.axis, h.axis);
      o.axis_error_deg = std::isfinite(angle) ? angle : -1;
      if (!p.side.empty() && h.type == "lever" && camera != frame.truth->T_world_sensor.end()) {
        const Eigen::Vector3d axis_camera = camera->second.rotation().transpose() * h.axis;
        o.side = p.side == (axis_camera.x() < 0 ? "left" : "right") ? 1 : 0;
      }
      o.within = within_caging(p.position - h.position,
                               visible[static_cast<std::size_t>(j)]->normal, options);
    }
    result.false_predictions += static_cast<int>(predicted.size() - matches.size());
    for (HandleObservation& o : seen) result.observations.push_back(std::move(o));
  }
  return result;
}

void merge_handles(HandleResult& into, const HandleResult& from) {
  if (into.sensor.empty()) into.sensor = from.sensor;
  into.observations.insert(into.observations.end(), from.observations.begin(),
                           from.observations.end());
  into.frames += from.frames;
  into.empty_frames += from.empty_frames;
  into.empty_frames_false += from.empty_frames_false;
  into.predictions += from.predictions;
  into.false_predictions += from.false_predictions;
  into.frames_without_view += from.frames_without_view;
}

nlohmann::json handles_json(const HandleResult& result, const EvalOptions& options) {
  nlohmann::json j;
  j["sensor"] = result.sensor;
  j["match_radius_m"] = options.handle_match_radius_m;
  j["frames"] = result.frames;
  j["frames_without_handle"] = result.empty_frames;
  j["frames_without_handle_with_false_handle"] = result.empty_frames_false;
  j["false_handle_rate"] = rate(result.empty_frames_false, result.empty_frames);
  j["predictions"] = result.predictions;
  j["unmatched_predictions"] = result.false_predictions;
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  };
  j["bands"] = nlohmann::json::array();
  for (const Band& band : bands()) {
    for (const std::string type : {"", "lever", "knob"}) {
      const BandRow row = summarize_band(result, band, type);
      if (row.handles == 0) continue;
      j["bands"].push_back({{"band", band.name},
                            {"type", type.empty() ? "all" : type},
                            {"handles", row.handles},
                            {"found", row.found},
                            {"detection_rate", rate(row.found, row.handles)},
                            {"within_caging", row.within},
                            {"median_error_m", number(row.error.median)},
                            {"p90_error_m", number(row.error.p90)},
                            {"median_lever_axis_deg", number(row.lever_axis.median)},
                            {"median_knob_axis_deg", number(row.knob_axis.median)},
                            {"levers_with_side", row.sided},
                            {"lever_side_right", row.side_right}});
    }
  }
  return j;
}

std::string handles_markdown(const HandleResult& result, const EvalOptions& options) {
  std::string md = "### Handles in view of `" + result.sensor +
                   "` (handle paper, \"Results\"; found: a reported handle within " +
                   fixed(100 * options.handle_match_radius_m, 0) + " cm of the grasp point)\n\n";
  MarkdownTable table({"distance", "type", "handles", "found", "rate %", "median error (cm)",
                       "p90 error (cm)", "within caging %", "lever axis median (deg)",
                       "knob axis median (deg)", "lever side right %"});
  for (const Band& band : bands()) {
    for (const std::string type : {"", "lever", "knob"}) {
      const BandRow row = summarize_band(result, band, type);
      if (row.handles == 0) continue;
      table.row({band.name, type.empty() ? "all" : type, std::to_string(row.handles),
                 std::to_string(row.found), percent(row.found, row.handles),
                 fixed(100 * row.error.median, 2), fixed(100 * row.error.p90, 2),
                 percent(row.within, row.found), fixed(row.lever_axis.median, 1),
                 fixed(row.knob_axis.median, 1), percent(row.side_right, row.sided)});
    }
  }
  md += table.str() + "\n";
  md += "Frames without a visible handle: " + std::to_string(result.empty_frames) + " of " +
        std::to_string(result.frames) +
        "; with a reported handle (false handles): " + std::to_string(result.empty_frames_false) +
        " (" + percent(result.empty_frames_false, result.empty_frames) +
        " %). Reported handles matching no visible handle: " +
        std::to_string(result.false_predictions) + " of " + std::to_string(result.predictions) +
        ".";
  if (result.frames_without_view > 0)
    md += " Frames whose ground truth lists no handles_in_view for `" + result.sensor +
          "` (not scored): " + std::to_string(result.frames_without_view) + ".";
  md += "\n\n";
  return md;
}

}  // namespace lintel::groundtruth
