#include "sim/groundtruth.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace lintel::sim {
namespace {

using Eigen::Vector3d;
using json = nlohmann::ordered_json;

// Rounded to 0.1 micrometre so the file stays readable; far below any sensor's resolution.
double tidy(double value) {
  const double rounded = std::round(value * 1e7) / 1e7;
  return rounded == 0 ? 0.0 : rounded;  // no "-0.0"
}

json vec(const Vector3d& v) {
  return json::array({tidy(v.x()), tidy(v.y()), tidy(v.z())});
}

json quad(const std::array<Vector3d, 4>& corners, const Eigen::Isometry3d& T) {
  json out = json::array();
  for (const Vector3d& c : corners) out.push_back(vec(T * c));
  return out;
}

json pose(const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1;  // one canonical sign
  return json{{"xyz", vec(T.translation())},
              {"quat_xyzw", json::array({tidy(q.x()), tidy(q.y()), tidy(q.z()), tidy(q.w())})}};
}

// The first surface along the ray from `origin` to `p` is at `p` (within `tolerance`) or belongs
// to one of `own_objects`.
bool unoccluded(const World& world, const Vector3d& origin, const Vector3d& p,
                const std::vector<int>& own_objects, double tolerance) {
  const double distance = (p - origin).norm();
  const Hit hit = world.cast(Ray{origin, (p - origin) / distance}, false, distance + 1.0);
  if (!hit.found() || hit.t >= distance - tolerance) return true;
  const int object = world.primitive(hit.primitive).object;
  return std::find(own_objects.begin(), own_objects.end(), object) != own_objects.end();
}

}  // namespace

double visible_fraction(const World& world, const std::array<Vector3d, 4>& quad_corners,
                        const std::vector<int>& own_objects,
                        const Eigen::Isometry3d& T_scene_sensor, const FieldOfView& fov,
                        double tolerance) {
  constexpr int kAlong = 16, kUp = 24;  // samples across and up the quad
  const Eigen::Isometry3d T_sensor_scene = T_scene_sensor.inverse();
  const Vector3d origin = T_scene_sensor.translation();
  int visible = 0;
  for (int i = 0; i < kAlong; ++i) {
    for (int j = 0; j < kUp; ++j) {
      const double a = (i + 0.5) / kAlong, b = (j + 0.5) / kUp;
      const Vector3d p = quad_corners[0] + a * (quad_corners[1] - quad_corners[0]) +
                         b * (quad_corners[3] - quad_corners[0]);
      if (!fov(T_sensor_scene * p)) continue;
      visible += unoccluded(world, origin, p, own_objects, tolerance) ? 1 : 0;
    }
  }
  return static_cast<double>(visible) / (kAlong * kUp);
}

bool point_in_view(const World& world, const Vector3d& p, const std::vector<int>& own_objects,
                   const Eigen::Isometry3d& T_scene_camera, const Pinhole& camera, double min_z,
                   double max_z, double tolerance) {
  const Vector3d q = T_scene_camera.inverse() * p;
  if (q.z() < min_z || q.z() > max_z) return false;
  const double u = camera.fx * q.x() / q.z() + camera.cx, v = camera.fy * q.y() / q.z() + camera.cy;
  if (u < -0.5 || v < -0.5 || u >= camera.width - 0.5 || v >= camera.height - 0.5) return false;
  return unoccluded(world, T_scene_camera.translation(), p, own_objects, tolerance);
}

std::string groundtruth_json(
    const std::string& scenario, const Scene& scene, const Eigen::Isometry3d& T,
    const std::vector<GroundTruthFrame>& frames,
    const std::vector<std::pair<std::string, Eigen::Isometry3d>>& T_ee_sensor) {
  json root;
  root["format"] = "lintel-groundtruth";
  root["version"] = 1;
  root["scenario"] = scenario;
  json doors = json::array();
  for (const DoorTruth& d : scene.doors) {
    json door;
    door["id"] = d.id;
    door["corners"] = quad(d.corners, T);
    door["opening_corners"] = quad(d.opening_corners, T);
    door["center"] = vec(T * d.center);
    door["normal"] = vec(T.linear() * d.normal);
    door["width"] = tidy(d.width);
    door["height"] = tidy(d.height);
    door["hinge_axis"] =
        json{{"point", vec(T * d.hinge_point)}, {"direction", vec(T.linear() * d.hinge_direction)}};
    door["hinge_side"] = d.hinge_side;
    door["opening_angle_deg"] = tidy(d.angle_deg);
    door["state"] = d.state;
    if (d.handle) {
      door["handle"] = json{{"position", vec(T * d.handle->position)},
                            {"axis", vec(T.linear() * d.handle->axis)},
                            {"type", d.handle->type},
                            {"side", d.handle->side}};
    } else {
      door["handle"] = nullptr;
    }
    if (!d.double_door.empty()) door["double_door"] = d.double_door;
    doors.push_back(door);
  }
  root["doors"] = doors;
  json doorways = json::array();
  for (const DoorwayTruth& w : scene.doorways) {
    json doorway;
    doorway["id"] = w.id;
    if (!w.door.empty()) doorway["door"] = w.door;
    doorway["center"] = vec(T * w.center);
    doorway["normal"] = vec(T.linear() * w.normal);
    doorway["width"] = tidy(w.width);
    doorway["height"] = tidy(w.height);
    doorways.push_back(doorway);
  }
  root["doorways"] = doorways;
  // Extension (docs/sim.md): every AprilTag, corners in the detector's order.
  json tags = json::array();
  for (const TagTruth& t : scene.tags) {
    json tag;
    tag["id"] = t.id;
    tag["family"] = t.family;
    tag["size"] = tidy(t.size);
    if (!t.board.empty()) tag["board"] = t.board;
    tag["corners"] = quad(t.corners, T);
    tag["T_world_tag"] = pose(T * t.pose);
    tags.push_back(tag);
  }
  root["tags"] = tags;
  if (!T_ee_sensor.empty()) {  // extension: eye-in-hand sensors (robot_poses.csv has T_base_ee)
    json sensors = json::object();
    for (const auto& [name, T_ee] : T_ee_sensor) sensors[name] = json{{"T_ee_sensor", pose(T_ee)}};
    root["arm"] = json{{"sensors", sensors}};
  }
  json out_frames = json::array();
  for (const GroundTruthFrame& f : frames) {
    json frame;
    frame["frame"] = f.frame;
    frame["t"] = tidy(f.t);
    frame["T_world_base"] = pose(f.T_world_base);
    json sensors = json::object();
    for (const auto& [name, pose_world] : f.T_world_sensor)
      sensors[name] = json{{"T_world_sensor", pose(pose_world)}};
    frame["sensors"] = sensors;
    json visible = json::object();
    for (const auto& [id, fraction] : f.visible) visible[id] = std::round(fraction * 1e4) / 1e4;
    frame["visible"] = visible;
    if (!f.handle_hits.empty()) {
      json hits = json::object();
      for (const auto& [id, count] : f.handle_hits) hits[id] = count;
      frame["handle_hits"] = hits;
    }
    if (!f.handles_in_view.empty()) {
      json in_view = json::object();
      for (const auto& [sensor, ids] : f.handles_in_view) in_view[sensor] = ids;
      frame["handles_in_view"] = in_view;
    }
    out_frames.push_back(frame);
  }
  root["frames"] = out_frames;
  return root.dump(1) + "\n";
}

}  // namespace lintel::sim
