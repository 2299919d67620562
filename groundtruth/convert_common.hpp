// Shared pieces of the converters: the intrinsics YAML, the `.partial` output folder, and
// the sensor.yaml text in the dataset format (docs/formats.md).
//
// Intrinsics YAML (docs/evaluation.md, "Converting recordings"):
//   fx: 525            # px; fx fy cx cy required
//   fy: 525
//   cx: 319.5
//   cy: 239.5
//   width: 640         # px; optional for image folders (read from the first image)
//   height: 480
//   distortion: [k1, k2, p1, p2, k3]            # optional
//   depth_scale: 0.001                          # optional, depth PNGs only (default 0.001)
//   T_base_sensor: {xyz: [0, 0, 1.0], rpy_deg: [-90, 0, -90]}   # optional (default: convert.hpp,
//                                                                #  SensorPoseOptions)
//   frame: camera_optical                       # optional sensor frame name
// The camera keys may also sit under `intrinsics:` as in sensor.yaml.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lintel::groundtruth {

struct ConvertCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;  // 0: not given
  std::vector<double> distortion;
  std::optional<double> depth_scale;
  std::array<double, 3> xyz{0, 0, 0};
  std::array<double, 3> rpy_deg{-90, 0, -90};  // optical frame looking along base x
  bool pose_given = false;                     // the YAML stated T_base_sensor
  std::string frame;

  Eigen::Isometry3d T_base_sensor() const;
};

ConvertCamera read_convert_intrinsics(const std::filesystem::path& file);

// out_dir.partial, created fresh; commit() renames it to out_dir. Removed if never committed.
class PartialFolder {
 public:
  explicit PartialFolder(std::filesystem::path out_dir);
  ~PartialFolder();
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;
  const std::filesystem::path& path() const { return partial_; }
  // Checks the written dataset with the strict reader, then renames.
  void commit();

 private:
  std::filesystem::path out_, partial_;
  bool committed_ = false;
};

// One sensor entry of sensor.yaml ("  name:\n    frame: ...").
std::string sensor_yaml_entry(const std::string& sensor, const std::string& frame_name,
                              const ConvertCamera& camera);

std::string format_number(double value);  // shortest text that reads back exactly
std::string frame_file_name(std::int64_t frame, const std::string& extension);  // 000012.png

// The files in `folder` whose lower-case extension is one of `extensions`, in name order.
std::vector<std::filesystem::path> list_files(const std::filesystem::path& folder,
                                              const std::vector<std::string>& extensions);

struct NumberedFile {
  std::int64_t frame;
  std::filesystem::path file;
};
// Frame numbers for files: their stems when every stem is an integer, else the name order.
// Sorted by frame; ConvertError when two files have the same number (7.png and 007.png).
std::vector<NumberedFile> number_files(const std::vector<std::filesystem::path>& files);

// Colour images for numbered depth files: by stem (integer stems compare as numbers, so 7.jpg
// pairs with 0007.exr), or, when no stem matches and the counts are equal, by name order.
// `partner[i]` is depth[i]'s colour image or empty; `unpaired` the colour images left over.
struct ColorPairing {
  std::vector<std::filesystem::path> partner;
  std::vector<std::filesystem::path> unpaired;
};
ColorPairing pair_color_files(const std::vector<NumberedFile>& depth,
                              const std::vector<std::filesystem::path>& color);

// A finite number in `cell`, or ConvertError "<where>'<cell>' is not a number".
double parse_number(const std::string& cell, const std::string& where);
// Lower-case file extension with its dot: ".exr".
std::string lower_extension(const std::filesystem::path& file);

}  // namespace lintel::groundtruth
