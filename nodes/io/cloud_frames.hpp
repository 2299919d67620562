// The frames of a cloud input (shared by io.pcd_source and io.dataset_source): a single
// .pcd file, a folder of .pcd files, or a dataset folder, resolved once in the source's
// constructor so that every configuration error surfaces before the graph runs.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lintel::io {

struct CloudFrame {
  std::filesystem::path file;  // empty: this dataset frame has no file for the sensor
  std::string source;          // relative to the input given (FrameInfo::source)
  std::int64_t frame = 0;
  double t = 0;  // seconds; 0 for inputs without time stamps
  std::optional<Eigen::Isometry3d> T_world_base;
  std::string missing_reason;  // why `file` is empty
};

struct CloudInput {
  std::vector<CloudFrame> frames;
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  bool is_dataset = false;
};

enum class InputKind { AnyCloudInput, DatasetOnly };

// Resolves `path`. Sensor pose precedence: `sensor_pose` ([x,y,z,roll,pitch,yaw] in m and
// deg, empty = not given) > the dataset's sensor.yaml > identity (a bare PCD is taken as
// already in the base frame). `sensor` picks the dataset sensor ("" = "cloud").
// Throws std::runtime_error subclasses with messages naming the path.
CloudInput resolve_cloud_input(const std::string& path, const std::string& sensor,
                               const std::vector<double>& sensor_pose, InputKind kind);

}  // namespace lintel::io
