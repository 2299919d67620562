// The one path every converter writes a dataset folder through (docs/formats.md, "Dataset
// folder"): the depth reader (16-bit PNG, or float EXR in metres with 1, 3 or 4 channels), the
// valid-depth check that drops frames without depth, colour copies, the sensor pose choice
// (convert.hpp, SensorPoseOptions), odometry re-based to the first written frame, and
// sensor.yaml + frames.csv written into `<out>.partial` and renamed when complete.
//
// Odometry: the converters give camera poses C_k = T_world_camera (optical frame) in the
// recording's world; with B = T_base_sensor, frames.csv gets
//   T_world_base_k = (C_0 B^-1)^-1 C_k B^-1,
// C_0 being the first written frame's pose, so the dataset's world is the base at that frame.
#pragma once

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"

namespace lintel::groundtruth {

// A depth image as the dataset stores it: uint16 in the sensor's depth_scale units.
struct DepthImage {
  cv::Mat units;              // CV_16UC1
  bool from_metres = false;   // EXR input, converted to millimetres; else a PNG, copied as is
  double valid_fraction = 0;  // pixels holding depth
};

// Reads one depth file: a 16-bit one-channel PNG, or a 32-bit float EXR in metres (the one
// channel holding data; NaN, <= 0 and beyond 65.535 m become 0). ConvertError naming the file.
DepthImage read_depth_image(const std::filesystem::path& file);

// The camera pose in the recording world, T_world_camera (optical frame).
using CameraPose = Eigen::Isometry3d;

// A pose from a translation and a quaternion; ConvertError "<where>quaternion ... is not unit
// length" when its norm is off by more than 1e-3 (columns in the wrong order, e.g. qw first).
CameraPose pose_from_xyz_quaternion(const Eigen::Vector3d& xyz, double qx, double qy, double qz,
                                    double qw, const std::string& where);

// T_base_sensor -> [x, y, z, roll_deg, pitch_deg, yaw_deg] with R = Rz(yaw) Ry(pitch) Rx(roll).
std::array<double, 6> xyz_rpy_deg_from_pose(const Eigen::Isometry3d& T);

// The levelled sensor pose (SensorPoseOptions, rule 3): base z = up, base x = the camera's
// viewing direction along the floor (its image-up direction when it looks straight down or up),
// base origin height_m below the camera.
Eigen::Isometry3d levelled_sensor_pose(const CameraPose& T_world_camera, const Eigen::Vector3d& up,
                                       double height_m);

class DatasetWriter {
 public:
  DatasetWriter(const std::filesystem::path& out_dir, std::string description);
  const std::filesystem::path& path() const { return partial_.path(); }

  // The sensors, before the first frame. A camera with width 0 takes the size of its first
  // image. PNG depth is copied with the YAML's depth_scale, or default_png_depth_scale.
  void set_depth_sensor(const std::string& frame_name, const ConvertCamera& camera,
                        double default_png_depth_scale);
  void set_color_sensor(const std::string& frame_name, const ConvertCamera& camera);

  struct Frame {
    std::int64_t frame = 0;
    double t = 0;
    std::filesystem::path depth;  // empty: no depth sensor
    std::filesystem::path color;  // empty: no colour image
    std::optional<CameraPose> T_world_camera;
  };
  // Writes the frame, or drops it (report: dropped) when its depth holds no valid value.
  // Frames must come in increasing frame number.
  void add(const Frame& frame);
  void note_unassociated(std::string what) { report_.unassociated.push_back(std::move(what)); }
  void warn(std::string what) { report_.warnings.push_back(std::move(what)); }
  int written() const { return report_.written; }  // frames written so far

  // Chooses T_base_sensor, writes frames.csv and sensor.yaml, checks the folder with the
  // dataset reader and renames it. ConvertError when no frame was written (`source` names the
  // input in the message).
  ConversionReport commit(const SensorPoseOptions& options, const std::string& source);

 private:
  struct Row {
    std::int64_t frame;
    double t;
    std::string depth, color;
    std::optional<CameraPose> T_world_camera;
  };
  struct Sensor {
    std::string frame_name;
    ConvertCamera camera;
  };
  void check_size(Sensor& sensor, const cv::Size& size, const std::filesystem::path& file,
                  const char* what);
  Eigen::Isometry3d choose_sensor_pose(const SensorPoseOptions& options);

  PartialFolder partial_;
  std::string description_;
  std::optional<Sensor> depth_, color_;
  double png_depth_scale_ = 0.001;
  bool any_exr_ = false, any_png_ = false;
  bool color_checked_ = false;
  double valid_sum_ = 0;
  std::vector<Row> rows_;
  ConversionReport report_;
};

}  // namespace lintel::groundtruth
