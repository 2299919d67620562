// Robot pose files (CSV as `lintel sim` writes robot_poses.csv, or YAML) with a unit check.
#include "calibration/robot_poses.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "calibration/types.hpp"

namespace lintel::calibration {
namespace {

Eigen::Isometry3d make_pose(const Eigen::Vector3d& xyz, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = xyz;
  return pose;
}

void check_quaternion(const Eigen::Quaterniond& q, const std::string& where) {
  if (std::abs(q.norm() - 1.0) > 1e-3)
    throw CalibrationError(where + ": quaternion norm " + std::to_string(q.norm()) +
                           " is not 1 (expected qx qy qz qw of a rotation)");
}

std::vector<Eigen::Isometry3d> load_csv(const std::string& path, std::istream& in) {
  std::string line;
  if (!std::getline(in, line)) throw CalibrationError(path + ": empty file");
  if (line.find("qw") == std::string::npos)
    throw CalibrationError(path + ": the first line must be the header frame,x,y,z,qx,qy,qz,qw");
  std::vector<Eigen::Isometry3d> poses;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::string field;
    std::vector<double> values;
    while (std::getline(fields, field, ',')) {
      try {
        values.push_back(std::stod(field));
      } catch (const std::exception&) {
        throw CalibrationError(path + ":" + std::to_string(line_number) + ": '" + field +
                               "' is not a number");
      }
    }
    if (values.size() != 8)
      throw CalibrationError(path + ":" + std::to_string(line_number) +
                             ": expected 8 columns "
                             "(frame,x,y,z,qx,qy,qz,qw), got " +
                             std::to_string(values.size()));
    const Eigen::Quaterniond q(values[7], values[4], values[5], values[6]);
    check_quaternion(q, path + ":" + std::to_string(line_number));
    poses.push_back(make_pose({values[1], values[2], values[3]}, q));
  }
  return poses;
}

std::vector<Eigen::Isometry3d> load_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw CalibrationError(path + ": " + e.what());
  }
  const YAML::Node list = root.IsMap() ? root["poses"] : root;
  if (!list || !list.IsSequence())
    throw CalibrationError(path + ": expected `poses: [{xyz, quat_xyzw | rpy_deg}, ...]`");
  std::vector<Eigen::Isometry3d> poses;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node entry = list[i];
    const std::string where = path + ": pose " + std::to_string(i);
    try {
      const auto xyz = entry["xyz"].as<std::vector<double>>();
      if (xyz.size() != 3) throw CalibrationError(where + ": xyz needs 3 numbers");
      Eigen::Quaterniond q;
      if (entry["quat_xyzw"]) {
        const auto v = entry["quat_xyzw"].as<std::vector<double>>();
        if (v.size() != 4) throw CalibrationError(where + ": quat_xyzw needs 4 numbers");
        q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
        check_quaternion(q, where);
      } else if (entry["rpy_deg"]) {
        const auto v = entry["rpy_deg"].as<std::vector<double>>();
        if (v.size() != 3) throw CalibrationError(where + ": rpy_deg needs 3 numbers");
        const double d = M_PI / 180.0;
        q = Eigen::AngleAxisd(v[2] * d, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(v[1] * d, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(v[0] * d, Eigen::Vector3d::UnitX());
      } else {
        throw CalibrationError(where + ": give quat_xyzw or rpy_deg");
      }
      poses.push_back(make_pose({xyz[0], xyz[1], xyz[2]}, q));
    } catch (const YAML::Exception& e) {
      throw CalibrationError(where + ": " + e.what());
    }
  }
  return poses;
}

}  // namespace

void check_robot_units(const std::vector<Eigen::Isometry3d>& poses, const std::string& where) {
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const double norm = poses[i].translation().norm();
    if (norm > 10.0)
      throw CalibrationError(where + ": pose " + std::to_string(i) + " is " + std::to_string(norm) +
                             " m from the base; translations look like "
                             "millimetres, give them in metres");
  }
}

std::vector<Eigen::Isometry3d> load_robot_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CalibrationError("cannot read robot poses " + path);
  const bool yaml = path.size() > 5 && (path.ends_with(".yaml") || path.ends_with(".yml"));
  std::vector<Eigen::Isometry3d> poses = yaml ? load_yaml(path) : load_csv(path, in);
  if (poses.empty()) throw CalibrationError(path + ": no robot poses");
  check_robot_units(poses, path);
  return poses;
}

}  // namespace lintel::calibration
