#include "groundtruth/truth.hpp"

#include <cmath>
#include <set>

#include "groundtruth/json_fields.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "lintel-groundtruth";
constexpr int kVersion = 1;
constexpr double kQuaternionNormTolerance = 1e-3;  // same rule as frames.csv

Eigen::Isometry3d read_pose(const JsonFields& f, const nlohmann::json& value,
                            const std::string& path) {
  const Eigen::Vector3d xyz = f.vec3(f.require(value, "xyz", path), path + ".xyz");
  const nlohmann::json& q = f.require(value, "quat_xyzw", path);
  if (!q.is_array() || q.size() != 4) f.fail(path + ".quat_xyzw", "must be 4 numbers qx qy qz qw");
  Eigen::Vector4d c;
  for (int i = 0; i < 4; ++i) c[i] = f.number(q[i], path + ".quat_xyzw");
  if (std::abs(c.norm() - 1.0) > kQuaternionNormTolerance)
    f.fail(path + ".quat_xyzw", "is not a unit quaternion (norm " + std::to_string(c.norm()) +
                                    "); the order is qx qy qz qw");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(c[3], c[0], c[1], c[2]).normalized().toRotationMatrix();
  T.translation() = xyz;
  return T;
}

TruthDoor read_door(const JsonFields& f, const nlohmann::json& d, const std::string& path) {
  TruthDoor door;
  door.id = f.text(f.require(d, "id", path), path + ".id");
  door.center = f.vec3(f.require(d, "center", path), path + ".center");
  door.normal = f.unit3(f.require(d, "normal", path), path + ".normal");
  door.width = f.number(f.require(d, "width", path), path + ".width");
  door.height = f.number(f.require(d, "height", path), path + ".height");
  door.state = f.text(f.require(d, "state", path), path + ".state");
  if (door.state != "closed" && door.state != "ajar" && door.state != "open")
    f.fail(path + ".state", "must be closed, ajar or open, not '" + door.state + "'");
  if (const auto* angle = f.optional(d, "opening_angle_deg"))
    door.opening_angle_deg = f.number(*angle, path + ".opening_angle_deg");
  const auto* handle = f.optional(d, "handle");
  if (handle != nullptr && !handle->is_null()) {
    const std::string hp = path + ".handle";
    TruthHandle h;
    h.position = f.vec3(f.require(*handle, "position", hp), hp + ".position");
    if (const auto* axis = f.optional(*handle, "axis")) h.axis = f.unit3(*axis, hp + ".axis");
    if (const auto* type = f.optional(*handle, "type")) h.type = f.text(*type, hp + ".type");
    door.handle = h;
  }
  return door;
}

TruthDoorway read_doorway(const JsonFields& f, const nlohmann::json& d, const std::string& path) {
  TruthDoorway doorway;
  doorway.id = f.text(f.require(d, "id", path), path + ".id");
  if (const auto* door = f.optional(d, "door"); door != nullptr && !door->is_null())
    doorway.door = f.text(*door, path + ".door");
  doorway.center = f.vec3(f.require(d, "center", path), path + ".center");
  doorway.normal = f.unit3(f.require(d, "normal", path), path + ".normal");
  doorway.width = f.number(f.require(d, "width", path), path + ".width");
  return doorway;
}

TruthFrame read_frame(const JsonFields& f, const nlohmann::json& d, const std::string& path) {
  TruthFrame frame;
  frame.frame = f.integer(f.require(d, "frame", path), path + ".frame");
  if (frame.frame < 0) f.fail(path + ".frame", "must be >= 0");
  if (const auto* t = f.optional(d, "t")) frame.t = f.number(*t, path + ".t");
  frame.T_world_base = read_pose(f, f.require(d, "T_world_base", path), path + ".T_world_base");
  if (const auto* sensors = f.optional(d, "sensors")) {
    if (!sensors->is_object()) f.fail(path + ".sensors", "must be an object of sensor: pose");
    for (auto it = sensors->begin(); it != sensors->end(); ++it) {
      const std::string sp = path + ".sensors." + it.key();
      frame.T_world_sensor[it.key()] =
          read_pose(f, f.require(it.value(), "T_world_sensor", sp), sp + ".T_world_sensor");
    }
  }
  if (const auto* visible = f.optional(d, "visible")) {
    if (!visible->is_object()) f.fail(path + ".visible", "must be an object of id: fraction");
    for (auto it = visible->begin(); it != visible->end(); ++it) {
      const double v = f.number(it.value(), path + ".visible." + it.key());
      if (v < 0 || v > 1) f.fail(path + ".visible." + it.key(), "must be within 0..1");
      frame.visible[it.key()] = v;
    }
  }
  if (const auto* hits = f.optional(d, "handle_hits")) {
    if (!hits->is_object()) f.fail(path + ".handle_hits", "must be an object of door id: count");
    for (auto it = hits->begin(); it != hits->end(); ++it) {
      const double n = f.number(it.value(), path + ".handle_hits." + it.key());
      if (n < 0 || n != std::floor(n))
        f.fail(path + ".handle_hits." + it.key(), "must be a whole number >= 0");
      frame.handle_hits[it.key()] = static_cast<int>(n);
    }
  }
  if (const auto* in_view = f.optional(d, "handles_in_view")) {
    if (!in_view->is_object())
      f.fail(path + ".handles_in_view", "must be an object of sensor: [door id, ...]");
    for (auto it = in_view->begin(); it != in_view->end(); ++it) {
      const std::string sp = path + ".handles_in_view." + it.key();
      if (!it.value().is_array()) f.fail(sp, "must be an array of door ids");
      std::vector<std::string>& ids = frame.handles_in_view[it.key()];
      for (std::size_t i = 0; i < it.value().size(); ++i)
        ids.push_back(f.text(it.value()[i], sp + "[" + std::to_string(i) + "]"));
    }
  }
  return frame;
}

}  // namespace

double TruthFrame::visibility(const std::string& id) const {
  const auto it = visible.find(id);
  return it == visible.end() ? 0.0 : it->second;
}

const TruthFrame* GroundTruth::find_frame(std::int64_t frame) const {
  for (const TruthFrame& f : frames)
    if (f.frame == frame) return &f;
  return nullptr;
}

const TruthDoor* GroundTruth::find_door(const std::string& id) const {
  for (const TruthDoor& d : doors)
    if (d.id == id) return &d;
  return nullptr;
}

GroundTruth read_groundtruth(const fs::path& file) {
  const nlohmann::json root = read_json_file(file, "the ground truth file");
  const JsonFields f(file.string());
  if (!root.is_object()) f.fail("", "must hold a JSON object");
  const std::string format = f.text(f.require(root, "format", ""), "format");
  if (format != kFormat) f.fail("format", "is '" + format + "', expected '" + kFormat + "'");
  const std::int64_t version = f.integer(f.require(root, "version", ""), "version");
  if (version != kVersion)
    f.fail("version", "is " + std::to_string(version) + "; this lintel reads version " +
                          std::to_string(kVersion) + " only");

  GroundTruth gt;
  gt.file = file;
  if (const auto* scenario = f.optional(root, "scenario"))
    gt.scenario = f.text(*scenario, "scenario");
  std::set<std::string> ids;
  auto unique_id = [&](const std::string& id, const std::string& path) {
    if (!ids.insert(id).second) f.fail(path + ".id", "'" + id + "' is used twice");
  };
  if (const auto* doors = f.optional(root, "doors")) {
    f.array(*doors, "doors");
    for (std::size_t i = 0; i < doors->size(); ++i) {
      const std::string path = "doors[" + std::to_string(i) + "]";
      gt.doors.push_back(read_door(f, (*doors)[i], path));
      unique_id(gt.doors.back().id, path);
    }
  }
  if (const auto* doorways = f.optional(root, "doorways")) {
    f.array(*doorways, "doorways");
    for (std::size_t i = 0; i < doorways->size(); ++i) {
      const std::string path = "doorways[" + std::to_string(i) + "]";
      gt.doorways.push_back(read_doorway(f, (*doorways)[i], path));
      unique_id(gt.doorways.back().id, path);
      const std::string& door = gt.doorways.back().door;
      if (!door.empty() && gt.find_door(door) == nullptr)
        f.fail(path + ".door", "names door '" + door + "', which is not in doors[]");
    }
  }
  const nlohmann::json& frames = f.array(f.require(root, "frames", ""), "frames");
  std::set<std::int64_t> numbers;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string path = "frames[" + std::to_string(i) + "]";
    gt.frames.push_back(read_frame(f, frames[i], path));
    if (!numbers.insert(gt.frames.back().frame).second)
      f.fail(path + ".frame", "frame " + std::to_string(gt.frames.back().frame) + " appears twice");
  }
  return gt;
}

}  // namespace lintel::groundtruth
