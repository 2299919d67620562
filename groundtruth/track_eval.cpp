// Tracking metric, scoring and JSON (Markdown and plots: track_report.cpp). Definitions:
// track_eval.hpp and docs/evaluation.md, "Tracking".
#include "groundtruth/track_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "groundtruth/geometry.hpp"

namespace lintel::groundtruth {

namespace {

nlohmann::json number_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

std::string door_list(const GroundTruth& truth) {
  std::string out;
  for (const TruthDoor& d : truth.doors) {
    if (!out.empty()) out += ", ";
    out += d.id;
  }
  return out;
}

// The ground-truth door whose leaf centre is nearest `p` (first in file order on ties).
const TruthDoor* nearest_door(const GroundTruth& truth, const Eigen::Vector3d& p,
                              double& distance) {
  const TruthDoor* best = nullptr;
  distance = std::numeric_limits<double>::infinity();
  for (const TruthDoor& d : truth.doors) {
    const double dist = (d.center - p).norm();
    if (dist < distance) {
      distance = dist;
      best = &d;
    }
  }
  return best;
}

// The door's own axes, as the door metric uses them: normal (horizontal part of the leaf
// normal), vertical (world z), lateral = vertical x normal (along the width).
void door_axes(const TruthDoor& door, Eigen::Vector3d& lateral, Eigen::Vector3d& normal) {
  normal = horizontal(door.normal);
  if (normal.norm() < 1e-9) normal = Eigen::Vector3d::UnitX();
  normal.normalize();
  lateral = Eigen::Vector3d::UnitZ().cross(normal);
}

const TruthDoor& choose_target(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                               const EvalOptions& options, TrackResult& result) {
  if (!options.track_target.empty()) {
    const TruthDoor* door = truth.find_door(options.track_target);
    if (door == nullptr)
      throw EvalError("tracking target '" + options.track_target + "' is not a door of " +
                      truth.file.string() + " (doors: " + door_list(truth) + ")");
    result.target_reason = "given (--target)";
    return *door;
  }
  for (const EvalFrame& f : frames) {
    if (f.results->doors.empty()) continue;
    double distance = 0;
    const TruthDoor* door = nearest_door(truth, f.results->doors.front().center, distance);
    result.target_reason = "nearest ground-truth door to the first predicted door centre (frame " +
                           std::to_string(f.results->frame) + ", " + fixed(distance, 3) +
                           " m); choose another with --target";
    return *door;
  }
  result.target_reason = "no frame predicts a door; the first ground-truth door";
  return truth.doors.front();
}

}  // namespace

int TrackResult::updated() const {
  int n = 0;
  for (const auto& [status, count] : statuses)
    if (status == "init" || status == "updated") n += count;
  return n;
}

const TrackFrame* TrackResult::last_target() const {
  for (auto it = frames.rbegin(); it != frames.rend(); ++it)
    if (it->has_target) return &*it;
  return nullptr;
}

double TrackResult::max_handle_jump(std::int64_t& frame) const {
  double worst = std::nan("");
  const TrackFrame* previous = nullptr;
  for (const TrackFrame& f : frames) {
    if (!f.has_handle) {
      previous = nullptr;  // a frame without a handle breaks the pair
      continue;
    }
    if (previous != nullptr) {
      const double jump = (f.handle_world - previous->handle_world).norm();
      if (!(jump <= worst)) {
        worst = jump;
        frame = f.frame;
      }
    }
    previous = &f;
  }
  return worst;
}

const TrackFrame* TrackResult::last_handle() const {
  for (auto it = frames.rbegin(); it != frames.rend(); ++it)
    if (it->has_handle) return &*it;
  return nullptr;
}

Eigen::Vector3d TrackResult::recent_handle_abs(int& count) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  count = 0;
  for (auto it = frames.rbegin(); it != frames.rend() && count < last_frames; ++it) {
    if (!it->has_handle) continue;
    sum += it->handle_error.cwiseAbs();
    ++count;
  }
  if (count == 0) return Eigen::Vector3d::Constant(std::nan(""));
  return sum / count;
}

double TrackResult::mean_iou(int& count) const {
  double sum = 0;
  count = 0;
  for (const TrackFrame& f : frames)
    if (f.has_target && f.iou) sum += *f.iou, ++count;
  return count > 0 ? sum / count : std::nan("");
}

const std::vector<TrackMetric>& track_metrics() {
  const double none = std::nan("");
  static const std::vector<TrackMetric> list = {
      {"width_m", "width (m)", [](const TrackFrame& f) { return f.width_error; }, false,
       kTrackSizeTargetM},
      {"height_m", "height (m)", [](const TrackFrame& f) { return f.height_error; }, false,
       kTrackSizeTargetM},
      {"center_m", "centre (m)", [](const TrackFrame& f) { return f.center_error; }, false, none},
      {"normal_deg", "normal (deg)", [](const TrackFrame& f) { return f.normal_error_deg; }, false,
       none},
      {"handle_lateral_m", "handle lateral (m)",
       [](const TrackFrame& f) { return f.handle_error.x(); }, true, kTrackHandleTargetM},
      {"handle_vertical_m", "handle vertical (m)",
       [](const TrackFrame& f) { return f.handle_error.y(); }, true, kTrackHandleTargetM},
      {"handle_normal_m", "handle normal (m)",
       [](const TrackFrame& f) { return f.handle_error.z(); }, true, kTrackHandleTargetM},
      {"handle_3d_m", "handle 3D (m)", [](const TrackFrame& f) { return f.handle_error_3d; }, true,
       none},
  };
  return list;
}

TrackResult evaluate_tracking(const GroundTruth& truth, const std::vector<EvalFrame>& frames,
                              const EvalOptions& options, const std::string& results_file,
                              std::vector<std::string>& warnings) {
  TrackResult result;
  result.scenario = truth.scenario;
  result.last_frames = options.track_last_frames;
  if (truth.doors.empty()) {
    warnings.push_back(truth.file.string() + ": lists no doors; tracking is not scored");
    return result;
  }
  const TruthDoor& target = choose_target(truth, frames, options, result);
  result.target = target.id;
  result.target_has_handle = target.handle.has_value();
  Eigen::Vector3d lateral, normal;
  door_axes(target, lateral, normal);
  int handles_without_truth = 0, extra_doors = 0;
  std::map<std::string, std::pair<int, int>> problems;  // problem -> first line, lines
  for (const EvalFrame& ef : frames) {
    const PredictedFrame& p = *ef.results;
    TrackFrame f;
    f.frame = p.frame;
    if (p.doors.empty()) {
      result.frames.push_back(f);
      continue;
    }
    extra_doors += static_cast<int>(p.doors.size()) - 1;
    const PredictedDoor& door = p.doors.front();
    f.has_target = true;
    ++result.with_target;
    if (door.track) {
      ++result.with_track;
      for (const std::string& problem : door.track->problems) {
        auto& [first_line, count] = problems[problem];
        if (count++ == 0) first_line = p.line;
      }
      f.status = door.track->status;
      f.iou = door.track->iou;
      f.measurements = door.track->measurements;
      if (!f.status.empty()) ++result.statuses[f.status];
      if (!door.track->strategy.empty()) result.strategy = door.track->strategy;
    }
    const TruthDoor* nearest = nearest_door(truth, door.center, f.nearest_distance_m);
    f.nearest = nearest->id;
    f.switched = nearest->id != target.id;
    result.switches += f.switched ? 1 : 0;
    f.width_error = door.width - target.width;
    f.height_error = door.height - target.height;
    f.center_error = (door.center - target.center).norm();
    f.normal_error_deg = axis_angle_deg(door.normal, target.normal);
    if (door.handle && target.handle) {
      const Eigen::Vector3d e = door.handle->position - target.handle->position;
      f.has_handle = true;
      f.handle_error = {e.dot(lateral), e.z(), e.dot(normal)};
      f.handle_error_3d = e.norm();
      f.handle_world = door.handle->position;
    } else if (door.handle) {
      ++handles_without_truth;
    }
    result.frames.push_back(f);
  }
  for (const auto& [problem, where] : problems)
    warnings.push_back(results_file + ":" + std::to_string(where.first) + ": " + problem +
                       (where.second > 1
                            ? " (and " + std::to_string(where.second - 1) + " more lines)"
                            : std::string()));
  if (handles_without_truth > 0)
    warnings.push_back("tracking: " + std::to_string(handles_without_truth) +
                       " frames predict a handle but target door '" + target.id + "' has none in " +
                       truth.file.string() + "; handle errors are not scored");
  if (extra_doors > 0)
    warnings.push_back("tracking: " + std::to_string(extra_doors) +
                       " predicted doors after doors[0] are ignored (doors[0] is the target)");
  if (result.with_target == 0)
    warnings.push_back("tracking: no results line predicts a door; nothing to score");
  else if (result.with_track == 0)
    warnings.push_back(
        "tracking: the results have no `track` extension; statuses and IoU are "
        "not reported (doors[0] is taken as the target)");
  return result;
}

nlohmann::json tracking_json(const TrackResult& r) {
  nlohmann::json j{{"target", r.target},
                   {"target_reason", r.target_reason},
                   {"scenario", r.scenario},
                   {"frames", r.frames.size()},
                   {"frames_with_target", r.with_target},
                   {"frames_with_track", r.with_track},
                   {"frames_updated", r.updated()},
                   {"target_switches", r.switches},
                   {"strategy", r.strategy},
                   {"last_frames", r.last_frames}};
  if (!r.label.empty()) j["label"] = r.label;
  j["statuses"] = r.statuses;
  int iou_frames = 0;
  j["mean_iou"] = number_or_null(r.mean_iou(iou_frames));
  j["iou_frames"] = iou_frames;
  j["targets"] = {{"handle_per_axis_m", kTrackHandleTargetM},
                  {"width_height_m", kTrackSizeTargetM}};
  nlohmann::json summary = nlohmann::json::object(), final = nlohmann::json::object();
  const TrackFrame* last = r.last_target();
  const TrackFrame* last_handle = r.last_handle();
  for (const TrackMetric& m : track_metrics()) {
    std::vector<double> values;
    for (const TrackFrame& f : r.frames)
      if (f.has_target && (!m.handle || f.has_handle)) values.push_back(std::abs(m.value(f)));
    const Summary s = summarize(values);
    summary[m.key] = {{"frames", s.count},
                      {"mean", number_or_null(s.mean)},
                      {"median", number_or_null(s.median)},
                      {"max", number_or_null(s.max)}};
    const TrackFrame* from = m.handle ? last_handle : last;
    final[m.key] = from ? number_or_null(m.value(*from)) : nlohmann::json(nullptr);
  }
  j["summary_abs"] = summary;
  j["final"] = final;
  j["final_frame"] = last ? nlohmann::json(last->frame) : nlohmann::json(nullptr);
  j["final_handle_frame"] =
      last_handle ? nlohmann::json(last_handle->frame) : nlohmann::json(nullptr);
  std::int64_t jump_frame = -1;
  const double jump = r.max_handle_jump(jump_frame);
  j["max_handle_jump_m"] = number_or_null(jump);
  j["max_handle_jump_frame"] = jump_frame >= 0 ? nlohmann::json(jump_frame) : nlohmann::json();
  int recent = 0;
  const Eigen::Vector3d h = r.recent_handle_abs(recent);
  j["handle_recent_abs"] = {{"frames", recent},
                            {"lateral_m", number_or_null(h.x())},
                            {"vertical_m", number_or_null(h.y())},
                            {"normal_m", number_or_null(h.z())}};
  nlohmann::json per_frame = nlohmann::json::array();
  for (const TrackFrame& f : r.frames) {
    nlohmann::json row{{"frame", f.frame}, {"target", f.has_target}};
    if (f.has_target) {
      row["status"] = f.status.empty() ? nlohmann::json(nullptr) : nlohmann::json(f.status);
      row["iou"] = f.iou ? nlohmann::json(*f.iou) : nlohmann::json(nullptr);
      row["measurements"] =
          f.measurements ? nlohmann::json(*f.measurements) : nlohmann::json(nullptr);
      row["nearest"] = f.nearest;
      row["nearest_distance_m"] = f.nearest_distance_m;
      row["switch"] = f.switched;
      for (const TrackMetric& m : track_metrics())
        row[m.key] =
            !m.handle || f.has_handle ? number_or_null(m.value(f)) : nlohmann::json(nullptr);
    }
    per_frame.push_back(row);
  }
  j["per_frame"] = per_frame;
  return j;
}

nlohmann::json tracking_comparison_json(const std::vector<TrackResult>& runs) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TrackResult& r : runs) {
    const nlohmann::json full = tracking_json(r);
    nlohmann::json row{{"label", r.label},
                       {"strategy", r.strategy},
                       {"target", r.target},
                       {"frames_with_target", r.with_target},
                       {"frames_updated", r.updated()},
                       {"mean_iou", full["mean_iou"]},
                       {"iou_frames", full["iou_frames"]},
                       {"target_switches", r.switches},
                       {"final", full["final"]},
                       {"handle_recent_abs", full["handle_recent_abs"]},
                       {"max_handle_jump_m", full["max_handle_jump_m"]}};
    const TrackFrame* last = r.last_target();
    row["measurements"] =
        last && last->measurements ? nlohmann::json(*last->measurements) : nlohmann::json(nullptr);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace lintel::groundtruth
