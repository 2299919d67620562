// Door ground truth from AprilTags over a dataset (thesis section 3.4, "AprilTag based approach";
// docs/groundtruth.md): per frame the tags of the layout are detected in the layout's camera, the
// leaf pose is fitted jointly to all visible leaf tags (door_pose.hpp), likewise the closed
// reference from the frame tags, and mapped to the world with the dataset's odometry
// (T_world_base) and the camera's T_base_sensor. Measurements are then smoothed over a short
// window (the thesis' averaging filter) and the static door is the largest set of measurements
// that agree; the result is written as the dataset's groundtruth.json (docs/formats.md).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "groundtruth/door_layout.hpp"

namespace lintel::groundtruth {

struct DoorFrameMeasurement {
  std::int64_t frame = 0;
  double t = 0;
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();  // odometry (identity without)
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  std::vector<int> leaf_tags, frame_tags;  // ids seen
  bool measured = false;                   // leaf pose found
  Eigen::Isometry3d T_camera_door = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_door = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> T_world_closed;  // from frame tags
  double rms_px = 0, max_px = 0;
  std::optional<double> hinge_angle_deg;
  // Smoothed over the window (valid when measured).
  std::array<Eigen::Vector3d, 4> smoothed_corners;  // world, groundtruth.json order
  Eigen::Vector3d smoothed_normal = Eigen::Vector3d::UnitZ();
  std::optional<double> smoothed_hinge_angle_deg;
  int smoothed_from = 0;  // measurements averaged
};

struct StaticDoor {
  bool found = false;
  std::array<Eigen::Vector3d, 4> corners;          // world, groundtruth.json order
  std::array<Eigen::Vector3d, 4> opening_corners;  // closed leaf (frame tags) or = corners
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(), up = Eigen::Vector3d::UnitY();
  double opening_angle_deg = 0;
  int frames = 0;  // measurements it averages
};

struct TagGroundTruth {
  DoorTagLayout layout;
  std::filesystem::path dataset;
  std::string scenario;  // the dataset's groundtruth.json scenario, or its folder name
  bool has_odometry = false;
  Eigen::Isometry3d T_base_sensor = Eigen::Isometry3d::Identity();
  TagCamera camera;
  int image_width = 0, image_height = 0;
  std::string hinge_reference;               // frame_tags | first_frame
  std::vector<DoorFrameMeasurement> frames;  // every dataset frame, in order
  StaticDoor door;
};

struct TagGroundTruthOptions {
  std::function<void(int done, int total)> on_progress;
  double static_tolerance_m = 0.02;  // corners within this belong to one static stretch
};

// Throws TagError (layout, dataset or image problems, naming the file).
TagGroundTruth measure_door_tags(const DoorTagLayout& layout, const std::filesystem::path& dataset,
                                 const TagGroundTruthOptions& options = {});

// groundtruth.json (lintel-groundtruth v1) with the `tag_door` extension.
nlohmann::json groundtruth_json(const TagGroundTruth& truth);

// Writes `json` to `out` atomically (temporary file + rename). An existing file that lintel
// groundtruth did not write (e.g. the simulator's) is replaced only with `force`, and is then
// kept as `<out>.bak` (or .bak.N). Returns the backup path, empty when none. Throws TagError.
std::filesystem::path write_groundtruth_file(const nlohmann::json& json,
                                             const std::filesystem::path& out, bool force);

}  // namespace lintel::groundtruth
