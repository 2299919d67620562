// Hand-made ground truth for the evaluation tests: a scene of doors and doorways seen from
// per-frame viewpoints, written as a dataset folder (sensor.yaml, frames.csv, empty cloud files,
// groundtruth.json), and results lines built as JSON.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lintel::testing {

// {"xyz": [...], "quat_xyzw": [...]} of a pose at xyz turned by yaw about z.
nlohmann::json pose_json(const Eigen::Vector3d& xyz, double yaw_deg = 0);
Eigen::Isometry3d pose(const Eigen::Vector3d& xyz, double yaw_deg = 0);
nlohmann::json vec(const Eigen::Vector3d& v);

struct GtScene {
  nlohmann::json doors = nlohmann::json::array();
  nlohmann::json doorways = nlohmann::json::array();
  nlohmann::json frames = nlohmann::json::array();
  std::string scenario = "test_scene";

  // A door leaf facing `normal`, handle optional (nullptr json = none).
  void add_door(const std::string& id, const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                double width, double height, const std::string& state,
                const nlohmann::json& handle = nullptr);
  void add_doorway(const std::string& id, const Eigen::Vector3d& center,
                   const Eigen::Vector3d& normal, double width, const std::string& door = "");
  // A frame with the robot at T_world_base and the `cloud` sensor at the base origin (1 m up).
  void add_frame(std::int64_t frame, const Eigen::Vector3d& base_xyz, double base_yaw_deg,
                 const std::map<std::string, double>& visible);

  nlohmann::json json() const;
  // Writes the dataset folder (frames.csv lists cloud/NNNNNN.pcd) and returns it.
  std::filesystem::path write(const std::filesystem::path& folder) const;
};

// One results line with the four arrays (empty unless given).
nlohmann::json result_line(std::int64_t frame, const std::string& source = "");
nlohmann::json doorway(const Eigen::Vector3d& center, const Eigen::Vector3d& normal,
                       double width = 0.9, double score = 1.0);
nlohmann::json door(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double width,
                    double height, const nlohmann::json& handle = nullptr);
nlohmann::json handle(const Eigen::Vector3d& position);

// Writes lines (one JSON object each) to folder/name and returns the path.
std::filesystem::path write_results(const std::filesystem::path& folder,
                                    const std::vector<nlohmann::json>& lines,
                                    const std::string& name = "results.jsonl");

std::filesystem::path shared_data();  // ${LINTEL_SOURCE_DIR}/../shared/data

}  // namespace lintel::testing
