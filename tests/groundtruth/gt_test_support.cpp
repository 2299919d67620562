#include "tests/groundtruth/gt_test_support.hpp"

#include <cstdio>
#include <fstream>

namespace lintel::testing {
namespace fs = std::filesystem;

Eigen::Isometry3d pose(const Eigen::Vector3d& xyz, double yaw_deg) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() =
      Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = xyz;
  return T;
}

nlohmann::json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json pose_json(const Eigen::Vector3d& xyz, double yaw_deg) {
  const Eigen::Quaterniond q(pose(xyz, yaw_deg).linear());
  return {{"xyz", vec(xyz)}, {"quat_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

void GtScene::add_door(const std::string& id, const Eigen::Vector3d& center,
                       const Eigen::Vector3d& normal, double width, double height,
                       const std::string& state, const nlohmann::json& handle_json) {
  doors.push_back({{"id", id},
                   {"center", vec(center)},
                   {"normal", vec(normal)},
                   {"width", width},
                   {"height", height},
                   {"state", state},
                   {"opening_angle_deg", state == "closed" ? 0.0 : (state == "ajar" ? 20.0 : 90.0)},
                   {"handle", handle_json}});
}

void GtScene::add_doorway(const std::string& id, const Eigen::Vector3d& center,
                          const Eigen::Vector3d& normal, double width, const std::string& door_id) {
  nlohmann::json d{{"id", id},
                   {"center", vec(center)},
                   {"normal", vec(normal)},
                   {"width", width},
                   {"height", 2.0}};
  if (!door_id.empty()) d["door"] = door_id;
  doorways.push_back(d);
}

void GtScene::add_frame(std::int64_t frame, const Eigen::Vector3d& base_xyz, double base_yaw_deg,
                        const std::map<std::string, double>& visible) {
  const Eigen::Isometry3d T_world_sensor =
      pose(base_xyz, base_yaw_deg) * pose(Eigen::Vector3d(0, 0, 1.0));
  const Eigen::Quaterniond q(T_world_sensor.linear());
  nlohmann::json sensor{{"xyz", vec(T_world_sensor.translation())},
                        {"quat_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
  frames.push_back({{"frame", frame},
                    {"t", 0.1 * static_cast<double>(frame)},
                    {"T_world_base", pose_json(base_xyz, base_yaw_deg)},
                    {"sensors", {{"cloud", {{"T_world_sensor", sensor}}}}},
                    {"visible", visible}});
}

nlohmann::json GtScene::json() const {
  return {{"format", "lintel-groundtruth"}, {"version", 1},
          {"scenario", scenario},           {"doors", doors},
          {"doorways", doorways},           {"frames", frames}};
}

fs::path GtScene::write(const fs::path& folder) const {
  fs::create_directories(folder / "cloud");
  std::ofstream(folder / "sensor.yaml")
      << "format: lintel-dataset\nversion: 1\nsensors:\n"
         "  cloud:\n    frame: laser\n"
         "    T_base_sensor: {xyz: [0, 0, 1.0], rpy_deg: [0, 0, 0]}\n";
  std::ofstream csv(folder / "frames.csv");
  csv << "frame,t,cloud,depth,color,left,right\n";
  for (const auto& f : frames) {
    char name[32];
    std::snprintf(name, sizeof name, "cloud/%06lld.pcd",
                  static_cast<long long>(f["frame"].get<std::int64_t>()));
    std::ofstream(folder / name) << "";
    csv << f["frame"].get<std::int64_t>() << "," << f["t"].get<double>() << "," << name << ",,,,\n";
  }
  std::ofstream(folder / "groundtruth.json") << json().dump(2);
  return folder;
}

nlohmann::json result_line(std::int64_t frame, const std::string& source) {
  return {{"frame", frame},
          {"t", 0.1 * static_cast<double>(frame)},
          {"source", source},
          {"doors", nlohmann::json::array()},
          {"doorways", nlohmann::json::array()},
          {"handles", nlohmann::json::array()},
          {"boxes", nlohmann::json::array()}};
}

nlohmann::json doorway(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double width,
                       double score) {
  return {{"center", vec(center)}, {"normal", vec(normal)}, {"width", width}, {"score", score}};
}

nlohmann::json door(const Eigen::Vector3d& center, const Eigen::Vector3d& normal, double width,
                    double height, const nlohmann::json& handle_json) {
  return {{"center", vec(center)},
          {"normal", vec(normal)},
          {"width", width},
          {"height", height},
          {"corners", nlohmann::json::array()},
          {"state", "closed"},
          {"angle_deg", 0.0},
          {"score", 1.0},
          {"handle", handle_json}};
}

nlohmann::json handle(const Eigen::Vector3d& position) {
  return {{"position", vec(position)}, {"axis", {0, 1, 0}}, {"score", 1.0}};
}

fs::path write_results(const fs::path& folder, const std::vector<nlohmann::json>& lines,
                       const std::string& name) {
  fs::create_directories(folder);
  const fs::path file = folder / name;
  std::ofstream out(file);
  for (const auto& line : lines) out << line.dump() << "\n";
  return file;
}

fs::path shared_data() {
  return fs::path(LINTEL_SOURCE_DIR) / ".." / "shared" / "data";
}

}  // namespace lintel::testing
