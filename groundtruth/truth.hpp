// Reader for groundtruth.json (docs/formats.md, "Ground truth", format lintel-groundtruth,
// version 1): doors, doorways and per-frame true poses and visibility, in the world frame.
// Strict about what evaluation uses (throws EvalError naming file, line or JSON path); keys it
// does not use are ignored so the simulator can extend the file.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lintel::groundtruth {

struct TruthHandle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // grasp point
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  std::string type;  // lever | knob
};

struct TruthDoor {
  std::string id;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // of the leaf
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0, height = 0;
  double opening_angle_deg = 0;
  std::string state;  // closed | ajar | open
  std::optional<TruthHandle> handle;
};

struct TruthDoorway {
  std::string id;
  std::string door;  // leaf in the opening; empty for an empty opening
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // on the floor
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
};

struct TruthFrame {
  std::int64_t frame = 0;
  double t = 0;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  std::map<std::string, Eigen::Isometry3d> T_world_sensor;
  std::map<std::string, double> visible;   // id -> fraction in view; absent = 0
  std::map<std::string, int> handle_hits;  // door id -> sensor returns on its handle (laser)
  // Camera -> doors whose handle grasp point it sees (simulator: in the image, unoccluded);
  // empty when the file does not say.
  std::map<std::string, std::vector<std::string>> handles_in_view;

  double visibility(const std::string& id) const;
};

struct GroundTruth {
  std::filesystem::path file;
  std::string scenario;
  std::vector<TruthDoor> doors;
  std::vector<TruthDoorway> doorways;
  std::vector<TruthFrame> frames;  // in file order

  const TruthFrame* find_frame(std::int64_t frame) const;
  const TruthDoor* find_door(const std::string& id) const;
};

GroundTruth read_groundtruth(const std::filesystem::path& file);

}  // namespace lintel::groundtruth
