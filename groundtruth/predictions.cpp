#include "groundtruth/predictions.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "groundtruth/eval.hpp"
#include "groundtruth/json_fields.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

constexpr int kResultsVersion = 1;

double score_of(const JsonFields& f, const nlohmann::json& object, const std::string& path) {
  const auto* score = f.optional(object, "score");
  return score == nullptr ? 0.0 : f.number(*score, path + ".score");
}

PredictedHandle read_handle(const JsonFields& f, const nlohmann::json& h, const std::string& path) {
  PredictedHandle handle;
  handle.position = f.vec3(f.require(h, "position", path), path + ".position");
  if (const auto* axis = f.optional(h, "axis")) handle.axis = f.vec3(*axis, path + ".axis");
  handle.score = score_of(f, h, path);
  if (const auto* side = f.optional(h, "side")) {
    handle.side = f.text(*side, path + ".side");
    if (handle.side != "left" && handle.side != "right")
      f.fail(path + ".side", "must be \"left\" or \"right\"");
  }
  return handle;
}

// The tracker extension is optional and read leniently: every malformed field is left unset
// and noted, so one odd value does not stop the evaluation (the tracking metric warns).
PredictedTrack read_track(const nlohmann::json& t, const std::string& path) {
  PredictedTrack track;
  if (!t.is_object()) {
    track.problems.push_back(path + ": must be an object, not " + std::string(t.type_name()));
    return track;
  }
  auto bad = [&](const char* key, const std::string& what) {
    track.problems.push_back(path + "." + key + ": " + what + "; ignored");
  };
  auto text = [&](const char* key, std::string& out) {
    const auto it = t.find(key);
    if (it == t.end() || it->is_null()) return;
    if (it->is_string())
      out = it->get<std::string>();
    else
      bad(key, "must be a string, not " + std::string(it->type_name()));
  };
  text("status", track.status);
  text("strategy", track.strategy);
  text("hinge", track.hinge);
  static const char* const kStatuses[] = {"init", "updated", "predicted", "suspended", "lost"};
  if (!track.status.empty() &&
      std::find(std::begin(kStatuses), std::end(kStatuses), track.status) == std::end(kStatuses)) {
    bad("status", "'" + track.status + "' is not init, updated, predicted, suspended or lost");
    track.status.clear();
  }
  if (const auto it = t.find("iou"); it != t.end() && !it->is_null()) {
    const double v = it->is_number() ? it->get<double>() : std::nan("");
    if (std::isfinite(v) && v >= 0 && v <= 1)
      track.iou = v;
    else
      bad("iou", "must be a number within 0..1 or null");
  }
  if (const auto it = t.find("measurements"); it != t.end() && !it->is_null()) {
    if (it->is_number_integer() && it->get<std::int64_t>() >= 0)
      track.measurements = it->get<std::int64_t>();
    else
      bad("measurements", "must be an integer >= 0");
  }
  if (const auto it = t.find("complete"); it != t.end() && !it->is_null()) {
    if (it->is_boolean())
      track.complete = it->get<bool>();
    else
      bad("complete", "must be true or false");
  }
  if (const auto it = t.find("updated_blocks"); it != t.end() && !it->is_null()) {
    if (!it->is_array()) {
      bad("updated_blocks", "must be an array of strings");
    } else {
      for (const auto& block : *it) {
        if (block.is_string())
          track.updated_blocks.push_back(block.get<std::string>());
        else
          bad("updated_blocks", "must be an array of strings");
      }
    }
  }
  return track;
}

PredictedDoor read_door(const JsonFields& f, const nlohmann::json& d, const std::string& path) {
  PredictedDoor door;
  door.center = f.vec3(f.require(d, "center", path), path + ".center");
  door.normal = f.unit3(f.require(d, "normal", path), path + ".normal");
  door.width = f.number(f.require(d, "width", path), path + ".width");
  door.height = f.number(f.require(d, "height", path), path + ".height");
  if (const auto* state = f.optional(d, "state")) door.state = f.text(*state, path + ".state");
  door.score = score_of(f, d, path);
  if (const auto* handle = f.optional(d, "handle"); handle != nullptr && !handle->is_null())
    door.handle = read_handle(f, *handle, path + ".handle");
  if (const auto* track = f.optional(d, "track"); track != nullptr && !track->is_null())
    door.track = read_track(*track, path + ".track");
  return door;
}

PredictedDoorway read_doorway(const JsonFields& f, const nlohmann::json& d,
                              const std::string& path) {
  PredictedDoorway doorway;
  doorway.center = f.vec3(f.require(d, "center", path), path + ".center");
  doorway.normal = f.unit3(f.require(d, "normal", path), path + ".normal");
  doorway.width = f.number(f.require(d, "width", path), path + ".width");
  doorway.score = score_of(f, d, path);
  return doorway;
}

PredictedBox read_box(const JsonFields& f, const nlohmann::json& b, const std::string& path) {
  PredictedBox box;
  box.class_name = f.text(f.require(b, "class", path), path + ".class");
  const nlohmann::json& xyxy = f.require(b, "xyxy", path);
  if (!xyxy.is_array() || xyxy.size() != 4) f.fail(path + ".xyxy", "must be 4 numbers x0 y0 x1 y1");
  box.x0 = f.number(xyxy[0], path + ".xyxy[0]");
  box.y0 = f.number(xyxy[1], path + ".xyxy[1]");
  box.x1 = f.number(xyxy[2], path + ".xyxy[2]");
  box.y1 = f.number(xyxy[3], path + ".xyxy[3]");
  if (box.x1 < box.x0 || box.y1 < box.y0)
    f.fail(path + ".xyxy", "must be left, top, right, bottom with right >= left, bottom >= top");
  box.score = f.number(f.require(b, "score", path), path + ".score");
  return box;
}

template <typename T, typename ReadOne>
std::vector<T> read_array(const JsonFields& f, const nlohmann::json& line, const char* key,
                          ReadOne read_one) {
  const nlohmann::json& items = f.array(f.require(line, key, ""), key);
  std::vector<T> out;
  for (std::size_t i = 0; i < items.size(); ++i)
    out.push_back(read_one(f, items[i], std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

PredictedFrame read_line(const JsonFields& f, const nlohmann::json& line) {
  if (!line.is_object()) f.fail("", "a results line must be a JSON object");
  PredictedFrame frame;
  if (const auto* version = f.optional(line, "version")) {
    const std::int64_t v = f.integer(*version, "version");
    if (v != kResultsVersion)
      f.fail("version", "is " + std::to_string(v) + "; this lintel reads results version " +
                            std::to_string(kResultsVersion) + " only");
  }
  frame.frame = f.integer(f.require(line, "frame", ""), "frame");
  if (frame.frame < 0) f.fail("frame", "must be >= 0");
  if (const auto* t = f.optional(line, "t")) frame.t = f.number(*t, "t");
  if (const auto* source = f.optional(line, "source")) frame.source = f.text(*source, "source");
  if (const auto* frame_id = f.optional(line, "frame_id")) {
    const std::string id = f.text(*frame_id, "frame_id");
    if (id != "base" && id != "world")
      f.fail("frame_id", "must be base or world, not '" + id + "'");
    frame.world = id == "world";
  }
  if (const auto* error = f.optional(line, "error")) {
    frame.error = f.text(*error, "error");
    return frame;  // failed frame: no result arrays
  }
  frame.doors = read_array<PredictedDoor>(f, line, "doors", read_door);
  frame.doorways = read_array<PredictedDoorway>(f, line, "doorways", read_doorway);
  frame.handles = read_array<PredictedHandle>(f, line, "handles", read_handle);
  frame.boxes = read_array<PredictedBox>(f, line, "boxes", read_box);
  return frame;
}

}  // namespace

std::string Predictions::where(const PredictedFrame& frame) const {
  return file.string() + ":" + std::to_string(frame.line);
}

Predictions read_predictions(const fs::path& file) {
  if (fs::is_directory(file))
    throw EvalError(file.string() + ": is a folder; give the results .jsonl file");
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::string message = file.string() + ": cannot open the results file";
    if (fs::exists(file.string() + ".partial"))
      message += " (a .partial file exists: that run was aborted or is still running)";
    throw EvalError(message);
  }
  Predictions predictions;
  predictions.file = file;
  std::map<std::int64_t, int> seen;  // frame -> line
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (text.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(number);
    nlohmann::json line;
    try {
      line = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
      throw EvalError(where + ": not valid JSON (column " + std::to_string(e.byte) +
                      "): " + e.what());
    }
    PredictedFrame frame = read_line(JsonFields(where), line);
    frame.line = number;
    const auto [it, inserted] = seen.emplace(frame.frame, number);
    if (!inserted)
      throw EvalError(where + ": frame " + std::to_string(frame.frame) +
                      " was already given on line " + std::to_string(it->second));
    predictions.frames.push_back(std::move(frame));
  }
  return predictions;
}

void move_to_world(PredictedFrame& frame, const Eigen::Isometry3d& T_world_base) {
  const Eigen::Matrix3d R = T_world_base.linear();
  for (auto& door : frame.doors) {
    door.center = T_world_base * door.center;
    door.normal = R * door.normal;
    if (door.handle) {
      door.handle->position = T_world_base * door.handle->position;
      door.handle->axis = R * door.handle->axis;
    }
  }
  for (auto& doorway : frame.doorways) {
    doorway.center = T_world_base * doorway.center;
    doorway.normal = R * doorway.normal;
  }
  for (auto& handle : frame.handles) {
    handle.position = T_world_base * handle.position;
    handle.axis = R * handle.axis;
  }
  frame.world = true;
}

}  // namespace lintel::groundtruth
