// `lintel convert`: real recordings -> dataset folders (docs/formats.md, "Dataset folder"),
// so they run through the same pipelines and `lintel eval` as simulated data.
// Every converter writes into `<out_dir>.partial`, checks it with the strict dataset reader and
// renames it to out_dir only when everything is written; out_dir must not exist yet. Errors
// throw ConvertError naming the file (and line or field). docs/evaluation.md, "Converting
// recordings", describes each input format.
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lintel::groundtruth {

class ConvertError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a conversion wrote and what it left out. A converter that writes nothing throws instead.
struct ConversionReport {
  int written = 0;                        // frames in the dataset
  std::vector<std::string> dropped;       // depth files without one valid depth value, not written
  std::vector<std::string> unassociated;  // inputs that found no partner (colour, depth, pose)
  std::vector<std::string> warnings;      // anything else the user should know
  double mean_valid_fraction = 0;         // of the written frames' depth pixels holding depth
  double min_valid_fraction = 0;
  std::string min_valid_file;  // the depth file with the lowest fraction
  std::string sensor_pose;     // the T_base_sensor written and how it was chosen
};

// Where the camera sits on the base (T_base_sensor), for converters with camera poses. The
// dataset's world is the base at the first written frame (docs/formats.md), so this choice also
// sets the world's axes. In order of precedence:
//  1. sensor_pose, when given;
//  2. T_base_sensor of the intrinsics YAML, when it states one;
//  3. when the recording world's up direction is known (world_up, or Record3D's gravity):
//     levelled from the first frame: base z up, base x the camera's viewing direction along the
//     floor, origin sensor_height_m below the camera; the world is then gravity-aligned;
//  4. else {xyz: [0, 0, 0], rpy_deg: [-90, 0, -90]}: base x along the first frame's viewing
//     direction, so the world is tilted by the first frame's pitch and roll.
struct SensorPoseOptions {
  std::optional<std::array<double, 6>> sensor_pose;  // x, y, z (m), roll, pitch, yaw (deg)
  std::optional<std::array<double, 3>> world_up;     // in the recording's world frame
  double sensor_height_m = 0;                        // levelled base: camera height above it
};

// Image folder (+ optional YOLO labels beside the images, or the DoorDetect layout
// images/ + labels/ + classes.txt) -> dataset folder with a `color` sensor: intrinsics from
// intrinsics_yaml, or, when it is empty, width/height of the first image with fx = fy = width
// and the principal point in the middle. frames.csv lists color/NNNNNN.<ext> (copies of the
// images in name order); the labels are copied to labels/NNNNNN.txt (+ labels/classes.txt).
// Returns the number of frames.
int convert_image_folder(const std::string& images_dir, const std::string& out_dir,
                         const std::string& intrinsics_yaml);

struct DepthFolderInput {
  std::string depth_dir;              // depth images: 16-bit PNG or float EXR (metres)
  std::string intrinsics_yaml;        // required: the depth camera
  std::string poses_csv;              // required: frame,t,x,y,z,qx,qy,qz,qw of T_world_camera
  std::string color_dir;              // optional: colour images, paired by file stem or name order
  std::string color_intrinsics_yaml;  // optional: the colour camera; default the depth camera's
};

// Depth images (16-bit PNG in depth_scale units, default mm; or 32-bit float EXR in metres,
// one channel, as OpenCV decodes it with 1, 3 or 4 channels) + intrinsics YAML + camera poses
// CSV (optical frame) -> dataset folder with a `depth` sensor (+ `color` when color_dir is
// given), depth/NNNNNN.png (uint16 mm for EXR input) and odometry. A frame whose depth holds no
// valid value (all zero, NaN or beyond 65.535 m) is dropped and named in `dropped`; when every
// frame is, ConvertError.
ConversionReport convert_depth_folder(const DepthFolderInput& input, const std::string& out_dir,
                                      const SensorPoseOptions& pose = {});

// TUM RGB-D layout (rgb.txt, depth.txt, groundtruth.txt: `timestamp tx ty tz qx qy qz qw` of the
// colour camera's optical frame in the world) -> dataset folder with `depth` and `color`
// sensors (the depth is registered to the colour camera, so both get intrinsics_yaml). Colour
// and depth are paired when their time stamps differ by at most max_dt_s; the pose at the
// depth time stamp is interpolated between the ground-truth samples on either side when both
// are within max_dt_s, else taken from the one that is; what finds no partner is counted in
// `unassociated`. depth_scale defaults to 1/5000 m (TUM's factor).
ConversionReport convert_tum(const std::string& tum_dir, const std::string& intrinsics_yaml,
                             double max_dt_s, const std::string& out_dir,
                             const SensorPoseOptions& pose = {});

// Record3D "EXR + JPG" export (metadata.json with K, w, h, fps, poses; depth EXR in metres,
// colour JPG) -> dataset folder with `depth` and `color` sensors. Poses are ARKit camera-to-
// world (camera x right, y up, z backwards; world y up, gravity-aligned): converted to the
// optical frame, and the sensor pose levelled by gravity unless pose.sensor_pose is given.
ConversionReport convert_record3d(const std::string& export_dir, const std::string& out_dir,
                                  const SensorPoseOptions& pose = {});

}  // namespace lintel::groundtruth
