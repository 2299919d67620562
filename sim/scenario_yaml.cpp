// Reads a scenario file: top-level keys, sensors, trajectory (or grid) and odometry drift.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "sim/error.hpp"
#include "sim/scenario.hpp"
#include "sim/yaml_check.hpp"

namespace lintel::sim {
namespace {

Mount read_mount(const YamlCheck& check, const YAML::Node& node, Mount mount,
                 const std::string& what) {
  if (!node) return mount;
  check.only_keys(node, {"xyz", "rpy_deg"}, what);
  if (node["xyz"]) mount.xyz = check.numbers(node["xyz"], 3, what + ".xyz");
  if (node["rpy_deg"]) mount.rpy_deg = check.numbers(node["rpy_deg"], 3, what + ".rpy_deg");
  return mount;
}

Pinhole read_pinhole(const YamlCheck& check, const YAML::Node& sensor, const std::string& what) {
  Pinhole k;
  if (const YAML::Node node = sensor["intrinsics"]) {
    const std::string w = what + ".intrinsics";
    check.only_keys(node, {"width", "height", "fx", "fy", "cx", "cy"}, w);
    k.width = check.get_int(node, "width", k.width, 8, 8192, w);
    k.height = check.get_int(node, "height", k.height, 8, 8192, w);
    k.fx = check.get(node, "fx", k.fx * k.width / 640.0, 1, 1e5, w);
    k.fy = check.get(node, "fy", k.fx, 1, 1e5, w);
    k.cx = check.get(node, "cx", (k.width - 1) / 2.0, -1e4, 1e4, w);
    k.cy = check.get(node, "cy", (k.height - 1) / 2.0, -1e4, 1e4, w);
  }
  if (const YAML::Node node = sensor["distortion"]) {
    k.distortion = check.numbers(node, 0, what + ".distortion");
    if (k.distortion.size() != 4 && k.distortion.size() != 5)
      check.fail(node, what + ".distortion must be k1 k2 p1 p2 [k3] (4 or 5 numbers)");
  }
  return k;
}

DepthSpec read_depth(const YamlCheck& check, const YAML::Node& node) {
  const std::string what = "sensors.depth";
  check.only_keys(
      node, {"model",     "mount",      "intrinsics",        "noise",       "min_range",
             "max_range", "lateral_px", "axial_a",           "axial_b",     "axial_z0",
             "tof_sigma", "baseline",   "disparity_step_px", "grazing_deg", "specular_dropout",
             "lidar_a",   "lidar_b",    "lidar_correlated",  "lidar_grid",  "edge_step",
             "edge_mix"},
      what);
  DepthSpec d;
  d.model = check.get_choice(node, "model", "kinect", {"kinect", "tof", "lidar"}, what);
  if (d.model == "tof") {  // L515 class
    d.min_range = 0.25;
    d.max_range = 9.0;
    d.lateral_px = 0.3;
    d.specular_dropout = 0.5;
  } else if (d.model == "lidar") {  // phone LiDAR: ARKit scene depth
    d.min_range = 0.05;
    d.max_range = 5.0;
    d.lateral_px = 0.3;
    d.specular_dropout = 0.3;
  }
  d.mount = read_mount(check, node["mount"], d.mount, what + ".mount");
  d.camera = read_pinhole(check, node, what);
  if (d.model == "lidar" && !node["intrinsics"]) {
    // ARKit's landscape depth map: 256x192, K of the 1920x1440 colour image (fx ~1590 px)
    // scaled by 256/1920.
    d.camera.width = 256;
    d.camera.height = 192;
    d.camera.fx = d.camera.fy = 212;
    d.camera.cx = 127.5;
    d.camera.cy = 95.5;
  }
  d.noise = check.get_bool(node, "noise", true, what);
  d.min_range = check.get(node, "min_range", d.min_range, 0.01, 100, what);
  d.max_range = check.get(node, "max_range", d.max_range, d.min_range, 100, what);
  d.lateral_px = check.get(node, "lateral_px", d.lateral_px, 0, 10, what);
  d.axial_a = check.get(node, "axial_a", d.axial_a, 0, 1, what);
  d.axial_b = check.get(node, "axial_b", d.axial_b, 0, 1, what);
  d.axial_z0 = check.get(node, "axial_z0", d.axial_z0, 0, 10, what);
  d.tof_sigma = check.get(node, "tof_sigma", d.tof_sigma, 0, 1, what);
  d.baseline = check.get(node, "baseline", d.baseline, 0.001, 1, what);
  d.disparity_step_px = check.get(node, "disparity_step_px", d.disparity_step_px, 1e-4, 10, what);
  d.grazing_deg = check.get(node, "grazing_deg", d.grazing_deg, 1, 90, what);
  d.specular_dropout = check.get(node, "specular_dropout", d.specular_dropout, 0, 1, what);
  d.lidar_a = check.get(node, "lidar_a", d.lidar_a, 0, 1, what);
  d.lidar_b = check.get(node, "lidar_b", d.lidar_b, 0, 1, what);
  d.lidar_correlated = check.get(node, "lidar_correlated", d.lidar_correlated, 0, 1, what);
  d.lidar_grid = check.get_int(node, "lidar_grid", d.lidar_grid, 2, 1000, what);
  d.edge_step = check.get(node, "edge_step", d.edge_step, 0.001, 10, what);
  d.edge_mix = check.get(node, "edge_mix", d.edge_mix, 0, 1, what);
  return d;
}

LaserSpec read_laser(const YamlCheck& check, const YAML::Node& node) {
  const std::string what = "sensors.laser";
  check.only_keys(
      node,
      {"mount", "noise", "fov_deg", "step_deg", "tilt_min_deg", "tilt_max_deg", "tilt_step_deg",
       "range_sigma", "min_range", "max_range", "intensity_scale", "intensity_noise"},
      what);
  LaserSpec l;
  l.mount = read_mount(check, node["mount"], l.mount, what + ".mount");
  l.noise = check.get_bool(node, "noise", true, what);
  l.fov_deg = check.get(node, "fov_deg", l.fov_deg, 1, 360, what);
  l.step_deg = check.get(node, "step_deg", l.step_deg, 0.01, 10, what);
  l.tilt_min_deg = check.get(node, "tilt_min_deg", l.tilt_min_deg, -90, 90, what);
  l.tilt_max_deg = check.get(node, "tilt_max_deg", l.tilt_max_deg, l.tilt_min_deg, 90, what);
  l.tilt_step_deg = check.get(node, "tilt_step_deg", l.tilt_step_deg, 0.01, 90, what);
  l.range_sigma = check.get(node, "range_sigma", l.range_sigma, 0, 1, what);
  l.min_range = check.get(node, "min_range", l.min_range, 0, 100, what);
  l.max_range = check.get(node, "max_range", l.max_range, l.min_range, 1000, what);
  l.intensity_scale = check.get(node, "intensity_scale", l.intensity_scale, 1, 1e6, what);
  l.intensity_noise = check.get(node, "intensity_noise", l.intensity_noise, 0, 1, what);
  return l;
}

CameraSpec read_camera(const YamlCheck& check, const YAML::Node& node, const std::string& what,
                       bool stereo) {
  std::vector<std::string> keys = {"mount",       "intrinsics",   "distortion", "noise",
                                   "noise_sigma", "blur_samples", "exposure_s"};
  if (stereo) keys.push_back("baseline");
  check.only_keys(node, keys, what);
  CameraSpec c;
  c.mount = read_mount(check, node["mount"], c.mount, what + ".mount");
  c.camera = read_pinhole(check, node, what);
  c.noise = check.get_bool(node, "noise", true, what);
  c.noise_sigma = check.get(node, "noise_sigma", c.noise_sigma, 0, 0.5, what);
  c.blur_samples = check.get_int(node, "blur_samples", c.blur_samples, 1, 64, what);
  c.exposure_s = check.get(node, "exposure_s", c.exposure_s, 0, 1, what);
  c.baseline = check.get(node, "baseline", c.baseline, 0.001, 5, what);
  return c;
}

PlanarPose planar_pose(const YamlCheck& check, const YAML::Node& node, const std::string& what) {
  const auto v = check.numbers(node, 3, what + " [x, y, yaw_deg]");
  return {v[0], v[1], v[2]};
}

TrajectorySpec read_trajectory(const YamlCheck& check, const YAML::Node& node) {
  const std::string what = "trajectory";
  check.expect_map(node, what);
  TrajectorySpec t;
  t.type = check.get_choice(node, "type", "static",
                            {"static", "approach", "lateral", "turn", "waypoints", "grid"}, what);
  const auto need = [&](const char* key) {
    if (!node[key]) check.fail(node, what + " of type " + t.type + " needs '" + key + "'");
    return node[key];
  };
  if (node["look_at"]) t.look_at = check.vec2(node["look_at"], what + ".look_at");
  if (t.type == "static") {
    check.only_keys(node, {"type", "pose", "look_at"}, what);
    t.keyframes = {node["pose"] ? planar_pose(check, node["pose"], what + ".pose") : PlanarPose{}};
  } else if (t.type == "approach" || t.type == "lateral") {
    check.only_keys(node, {"type", "from", "to", "yaw_deg", "look_at"}, what);
    const Eigen::Vector2d a = check.vec2(need("from"), what + ".from");
    const Eigen::Vector2d b = check.vec2(need("to"), what + ".to");
    double yaw = check.get(node, "yaw_deg", 0, -720, 720, what);
    if (t.type == "approach" && !node["yaw_deg"]) {
      constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
      yaw = std::atan2(b.y() - a.y(), b.x() - a.x()) * kRadToDeg;  // face the direction of travel
    } else if (t.type == "lateral" && !node["yaw_deg"] && !t.look_at) {
      check.fail(node, "trajectory of type lateral needs 'yaw_deg' or 'look_at'");
    }
    t.keyframes = {{a.x(), a.y(), yaw}, {b.x(), b.y(), yaw}};
  } else if (t.type == "turn") {
    check.only_keys(node, {"type", "at", "yaw_deg", "turn_deg"}, what);
    const Eigen::Vector2d at = check.vec2(need("at"), what + ".at");
    const double yaw = check.get(node, "yaw_deg", 0, -720, 720, what);
    const double turn = check.get(node, "turn_deg", 180, -720, 720, what);
    t.keyframes = {{at.x(), at.y(), yaw}, {at.x(), at.y(), yaw + turn}, {at.x(), at.y(), yaw}};
  } else if (t.type == "waypoints") {
    check.only_keys(node, {"type", "poses", "look_at"}, what);
    const YAML::Node poses = need("poses");
    check.expect_list(poses, what + ".poses");
    t.keyframes.clear();
    for (std::size_t i = 0; i < poses.size(); ++i)
      t.keyframes.push_back(
          planar_pose(check, poses[i], what + ".poses[" + std::to_string(i) + "]"));
    if (t.keyframes.empty()) check.fail(poses, what + ".poses is empty");
  } else {  // grid
    check.only_keys(
        node,
        {"type", "target", "normal_deg", "frames_per_cell", "cells", "offsets_deg", "distances"},
        what);
    t.target = check.vec2(need("target"), what + ".target");
    t.normal_deg = check.get(node, "normal_deg", 180, -360, 360, what);
    t.frames_per_cell = check.get_int(node, "frames_per_cell", 15, 1, 10000, what);
    if (const YAML::Node cells = node["cells"]) {
      check.expect_list(cells, what + ".cells");
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const auto v = check.numbers(
            cells[i], 2, what + ".cells[" + std::to_string(i) + "] [offset_deg, distance]");
        if (v[1] <= 0) check.fail(cells[i], what + ": a cell distance must be > 0 m");
        t.cells.push_back({v[0], v[1]});
      }
    } else {
      const auto offsets = check.numbers(need("offsets_deg"), 0, what + ".offsets_deg");
      const auto distances = check.numbers(need("distances"), 0, what + ".distances");
      for (const double offset : offsets)
        for (const double distance : distances) t.cells.push_back({offset, distance});
    }
    if (t.cells.empty()) check.fail(node, what + ": the grid has no cells");
  }
  return t;
}

ArmSpec read_arm(const YamlCheck& check, const YAML::Node& node, const Scenario& s) {
  const std::string what = "arm";
  check.only_keys(node, {"sensors", "poses"}, what);
  ArmSpec arm;
  if (!node["sensors"] || !node["poses"])
    check.fail(node, "arm needs 'sensors' (on the end effector) and 'poses'");
  check.expect_list(node["sensors"], "arm.sensors");
  for (std::size_t i = 0; i < node["sensors"].size(); ++i) {
    const YAML::Node item = node["sensors"][i];
    if (!item.IsScalar()) check.fail(item, "arm.sensors must list sensor names");
    const std::string name = item.Scalar();
    const bool present = (name == "depth" && s.depth) || (name == "laser" && s.laser) ||
                         (name == "color" && s.color) || (name == "stereo" && s.stereo);
    if (!present) check.fail(item, "arm.sensors: '" + name + "' is not under sensors");
    arm.sensors.push_back(name);
  }
  check.expect_list(node["poses"], "arm.poses");
  for (std::size_t i = 0; i < node["poses"].size(); ++i) {
    std::string w = "arm.poses[";
    w += std::to_string(i);
    w += "]";
    const Mount m = read_mount(check, node["poses"][i], Mount{{0, 0, 0}, {0, 0, 0}}, w);
    arm.poses.push_back(m.T_base_sensor());
  }
  if (arm.poses.empty()) check.fail(node["poses"], "arm.poses is empty");
  return arm;
}

}  // namespace

Eigen::Isometry3d ArmSpec::at(double frame, int frames) const {
  if (poses.size() == 1 || frames <= 1) return poses.front();
  const double s =
      std::clamp(frame / (frames - 1), 0.0, 1.0) * static_cast<double>(poses.size() - 1);
  const std::size_t i = std::min(static_cast<std::size_t>(s), poses.size() - 2);
  const double f = s - static_cast<double>(i);
  const Eigen::Quaterniond a(poses[i].linear()), b(poses[i + 1].linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = a.slerp(f, b).toRotationMatrix();
  T.translation() = (1 - f) * poses[i].translation() + f * poses[i + 1].translation();
  return T;
}

bool ArmSpec::carries(const std::string& sensor) const {
  return std::find(sensors.begin(), sensors.end(), sensor) != sensors.end();
}

Scenario parse_scenario(const std::string& text, const std::string& file) {
  const YamlCheck check(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw SimError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                   std::to_string(e.mark.column + 1) + ": error: not valid YAML: " + e.msg);
  }
  check.only_keys(root,
                  {"name", "description", "frames", "rate_hz", "materials", "scene", "sensors",
                   "main_sensor", "trajectory", "odometry", "arm"},
                  "the scenario");
  Scenario s;
  s.file = file;
  s.name = check.get_text(root, "name", "", "scenario");
  if (s.name.empty()) check.fail(root, "the scenario needs a 'name'");
  s.description = check.get_text(root, "description", "", "scenario");
  s.rate_hz = check.get(root, "rate_hz", s.rate_hz, 0.01, 1000, "scenario");
  s.scene.materials = default_materials();
  if (root["materials"]) read_materials(check, root["materials"], s.scene);
  if (!root["scene"]) check.fail(root, "the scenario needs a 'scene'");
  read_scene(check, root["scene"], s.scene);

  if (!root["sensors"])
    check.fail(root, "the scenario needs 'sensors' (depth, laser, color, stereo)");
  const YAML::Node sensors = root["sensors"];
  check.only_keys(sensors, {"depth", "laser", "color", "stereo"}, "sensors");
  if (sensors["depth"]) s.depth = read_depth(check, sensors["depth"]);
  if (sensors["laser"]) s.laser = read_laser(check, sensors["laser"]);
  if (sensors["color"]) s.color = read_camera(check, sensors["color"], "sensors.color", false);
  if (sensors["stereo"]) s.stereo = read_camera(check, sensors["stereo"], "sensors.stereo", true);
  if (!s.depth && !s.laser && !s.color && !s.stereo) check.fail(sensors, "sensors is empty");
  const std::string first = s.depth ? "depth" : s.laser ? "laser" : s.color ? "color" : "stereo";
  s.main_sensor = check.get_choice(root, "main_sensor", first,
                                   {"depth", "laser", "color", "stereo"}, "scenario");
  const bool present =
      (s.main_sensor == "depth" && s.depth) || (s.main_sensor == "laser" && s.laser) ||
      (s.main_sensor == "color" && s.color) || (s.main_sensor == "stereo" && s.stereo);
  if (!present)
    check.fail(root["main_sensor"], "main_sensor '" + s.main_sensor + "' is not under sensors");

  if (root["trajectory"]) s.trajectory = read_trajectory(check, root["trajectory"]);
  if (root["arm"]) s.arm = read_arm(check, root["arm"], s);
  const int natural = s.trajectory.natural_frames();
  s.frames =
      check.get_int(root, "frames", natural > 0 ? natural : s.frames, 1, 1000000, "scenario");
  if (const YAML::Node odometry = root["odometry"]) {
    check.only_keys(odometry,
                    {"x_sigma_per_sqrt_m", "y_sigma_per_sqrt_m", "yaw_sigma_deg_per_sqrt_m"},
                    "odometry");
    auto& o = s.odometry;
    o.x_sigma_per_sqrt_m =
        check.get(odometry, "x_sigma_per_sqrt_m", o.x_sigma_per_sqrt_m, 0, 1, "odometry");
    o.y_sigma_per_sqrt_m =
        check.get(odometry, "y_sigma_per_sqrt_m", o.y_sigma_per_sqrt_m, 0, 1, "odometry");
    o.yaw_sigma_deg_per_sqrt_m = check.get(odometry, "yaw_sigma_deg_per_sqrt_m",
                                           o.yaw_sigma_deg_per_sqrt_m, 0, 90, "odometry");
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SimError(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

}  // namespace lintel::sim
