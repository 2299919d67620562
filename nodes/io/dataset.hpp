// Reader for the lintel dataset folder (docs/formats.md, "Dataset folder", version 1):
//
//   sensor.yaml   format, version, and per sensor its frame name, T_base_sensor, intrinsics,
//                 depth_scale, distortion, stereo baseline
//   frames.csv    frame,t,cloud,depth,color,left,right[,x,y,z,qx,qy,qz,qw]
//
// The reader is strict: every problem throws DatasetError with "file:line: what is wrong",
// because a silently misread calibration produces plausible but wrong doors.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lintel::io {

class DatasetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The file columns of frames.csv, in column order; also the allowed sensor names.
inline constexpr std::array<const char*, 5> kDatasetSensors = {"cloud", "depth", "color", "left",
                                                               "right"};

struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  // pixels
  int width = 0, height = 0;              // pixels
};

struct SensorInfo {
  std::string name;   // cloud | depth | color | left | right
  std::string frame;  // frame name of the sensor, e.g. "laser", "camera_color_optical"
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  std::optional<CameraIntrinsics> intrinsics;  // required for depth, color, left, right
  std::optional<double> depth_scale;           // depth only: metres per stored unit
  std::vector<double> distortion;              // OpenCV order k1 k2 p1 p2 [k3 ...]; empty = none
  std::optional<double> baseline_m;            // left/right only: stereo baseline
  // `mount: arm`: the sensor rides on a robot arm's end effector; T_base_sensor is then
  // T_ee_sensor and robot_poses.csv gives T_base_ee per frame (DatasetFrame::T_base_ee).
  bool on_arm = false;
};

struct DatasetFrame {
  std::int64_t frame = 0;
  double t = 0;  // seconds
  // Paths relative to the dataset folder, indexed like kDatasetSensors; "" = no file.
  std::array<std::string, kDatasetSensors.size()> files;
  std::optional<Eigen::Isometry3d> T_world_base;  // odometry, when given
  std::optional<Eigen::Isometry3d> T_base_ee;     // robot_poses.csv, when a sensor is on the arm
  int csv_line = 0;                               // 1-based line in frames.csv

  const std::string& file(const std::string& sensor) const;
};

struct Dataset {
  std::filesystem::path root;
  std::map<std::string, SensorInfo> sensors;
  std::vector<DatasetFrame> frames;
  bool has_odometry = false;  // frames.csv has the x..qw columns

  const SensorInfo* find_sensor(const std::string& name) const;
};

// T_base_sensor of `sensor` at `frame`: T_base_ee * T_ee_sensor for a sensor on the arm.
Eigen::Isometry3d sensor_pose_at(const SensorInfo& sensor, const DatasetFrame& frame);

// True when `folder` is a directory holding frames.csv (what makes a folder a dataset).
bool is_dataset_folder(const std::filesystem::path& folder);

// Reads and checks sensor.yaml and frames.csv (and robot_poses.csv when a sensor is on the arm:
// header frame,x,y,z,qx,qy,qz,qw, T_base_ee in metres, a row for every frame); throws
// DatasetError naming file and line.
Dataset read_dataset(const std::filesystem::path& folder);

// The parts, for tests and tools that write datasets.
std::map<std::string, SensorInfo> read_sensor_yaml(const std::filesystem::path& file);
std::vector<DatasetFrame> read_frames_csv(const std::filesystem::path& file,
                                          const std::filesystem::path& root,
                                          bool* has_odometry = nullptr);

}  // namespace lintel::io
