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

#include "graph/node.hpp"
#include "nodes/io/pcd_load.hpp"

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
  // Neither the dataset nor sensor_pose gave the pose: each file's VIEWPOINT gives it.
  bool pose_from_viewpoint = false;
};

enum class InputKind { AnyCloudInput, DatasetOnly };

// Resolves `path`. Sensor pose precedence: `sensor_pose` ([x,y,z,roll,pitch,yaw] in m and
// deg, empty = not given) > the dataset's sensor.yaml > each bare PCD's VIEWPOINT (its points
// are taken as stored in the base frame, the VIEWPOINT as the sensor's pose there; identity
// when the file has none). `sensor` picks the dataset sensor ("" = "cloud").
// Throws std::runtime_error subclasses with messages naming the path.
CloudInput resolve_cloud_input(const std::string& path, const std::string& sensor,
                               const std::vector<double>& sensor_pose, InputKind kind);

// Steps a source through the frames of a CloudInput.
class CloudFrameReader {
 public:
  CloudFrameReader(CloudInput input, PointType point_type)
      : input_(std::move(input)), point_type_(point_type) {}
  const CloudInput& input() const { return input_; }
  std::size_t size() const { return input_.frames.size(); }

  // Fills the frame's FrameInfo and sets `cloud_port`; nullptr at the end. It advances
  // before loading, so a missing or corrupt file fails (throws for) only its own frame
  // and the next call moves on.
  const CloudFrame* next(graph::SourceContext& ctx, std::string_view cloud_port);
  // T_base_sensor of the frame `next` returned last (the input's, or its file's VIEWPOINT).
  const Eigen::Isometry3d& T_base_sensor() const { return T_base_sensor_; }

 private:
  CloudInput input_;
  PointType point_type_;
  std::size_t next_index_ = 0;
  Eigen::Isometry3d T_base_sensor_ = input_.T_base_sensor;
};

}  // namespace lintel::io
