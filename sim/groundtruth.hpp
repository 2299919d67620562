// Ground truth of a simulated dataset (docs/formats.md, groundtruth.json version 1): doors and
// doorways in the world frame (the base frame at frame 0), and per frame the true base and
// sensor poses and what fraction of each door and doorway the main sensor sees.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "sim/scene.hpp"
#include "sim/sensors.hpp"

namespace lintel::sim {

// Sensor-frame field-of-view test of the main sensor: true when a point (sensor frame) is
// inside the field of view and range.
using FieldOfView = std::function<bool(const Eigen::Vector3d& p_sensor)>;

// Fraction of a grid of sample points on `quad` (4 corners, in order) that the sensor sees:
// inside `fov` and not occluded (the first hit along the ray is at the point, within `tolerance`,
// or belongs to one of `own_objects`, e.g. the leaf's own handle). Glass never occludes.
double visible_fraction(const World& world, const std::array<Eigen::Vector3d, 4>& quad,
                        const std::vector<int>& own_objects,
                        const Eigen::Isometry3d& T_scene_sensor, const FieldOfView& fov,
                        double tolerance = 0.02);

// True when `camera` sees the grasp point `p` (scene frame): in front of it, projecting inside
// the image, within [min_z, max_z] along the optical axis, and the first surface along the ray
// is the point itself (within `tolerance`) or one of `own_objects` (the handle's surface, which
// the ray meets a bar or knob radius before its axis). Glass never occludes.
bool point_in_view(const World& world, const Eigen::Vector3d& p,
                   const std::vector<int>& own_objects, const Eigen::Isometry3d& T_scene_camera,
                   const Pinhole& camera, double min_z, double max_z, double tolerance = 0.02);

struct GroundTruthFrame {
  int frame = 0;
  double t = 0;
  Eigen::Isometry3d T_world_base;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> T_world_sensor;  // dataset sensor names
  std::vector<std::pair<std::string, double>> visible;                    // door/doorway id
  std::vector<std::pair<std::string, int>> handle_hits;  // door id -> laser returns on its handle
  // Camera sensor (dataset name) -> ids of the doors whose handle grasp point that camera sees
  // (handle_in_view); only for scenarios with a camera and a handle.
  std::vector<std::pair<std::string, std::vector<std::string>>> handles_in_view;
};

// groundtruth.json text. Scene-frame truth is mapped into the world with T_world_scene.
// `T_ee_sensor` (dataset sensor names on a robot arm's end effector) adds the `arm` extension.
std::string groundtruth_json(
    const std::string& scenario, const Scene& scene, const Eigen::Isometry3d& T_world_scene,
    const std::vector<GroundTruthFrame>& frames,
    const std::vector<std::pair<std::string, Eigen::Isometry3d>>& T_ee_sensor = {});

}  // namespace lintel::sim
