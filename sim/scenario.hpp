// A scenario: scene, sensors, trajectory and odometry model, read from YAML (docs/sim.md has
// the reference). Reading is strict: unknown keys, wrong types and out-of-range values throw
// SimError naming file:line:column.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "sim/scene.hpp"
#include "sim/sensors.hpp"
#include "sim/trajectory.hpp"

namespace YAML {
class Node;
}

namespace lintel::sim {

class YamlCheck;

// Sensors on a robot arm's end effector (eye in hand): their `mount` is T_ee_sensor, and the
// arm moves the end effector through T_base_ee keyframes, visited at equal frame spacing
// (linear in position, slerp in rotation). simulate() writes the true T_base_ee of every frame
// to robot_poses.csv.
struct ArmSpec {
  std::vector<std::string> sensors;      // scenario sensor names: depth, laser, color, stereo
  std::vector<Eigen::Isometry3d> poses;  // T_base_ee keyframes
  Eigen::Isometry3d at(double frame, int frames) const;
  bool carries(const std::string& sensor) const;
};

struct Scenario {
  std::string file, name, description;
  int frames = 20;
  double rate_hz = 10;
  SceneDesc scene;
  std::optional<DepthSpec> depth;    // dataset columns depth (+ cloud when there is no laser)
  std::optional<LaserSpec> laser;    // dataset column cloud
  std::optional<CameraSpec> color;   // dataset column color
  std::optional<CameraSpec> stereo;  // dataset columns left, right
  std::string main_sensor;           // depth | laser | color | stereo: visibility is for it
  TrajectorySpec trajectory;
  OdometrySpec odometry;
  std::optional<ArmSpec> arm;
};

Scenario load_scenario(const std::string& path);
// `file` is the name used in error messages.
Scenario parse_scenario(const std::string& text, const std::string& file);

// The `scene:` section (scene_yaml.cpp); materials must already hold defaults + the file's.
void read_scene(const YamlCheck& check, const YAML::Node& node, SceneDesc& scene);
void read_materials(const YamlCheck& check, const YAML::Node& node, SceneDesc& scene);

}  // namespace lintel::sim
