// convert_record3d: an iPhone/iPad LiDAR recording exported by Record3D as "EXR + JPG" ->
// dataset folder with `depth` and `color` sensors and odometry.
//   metadata.json  K (3x3 column-major, the colour image's), w, h (colour size), dw, dh (depth
//                  size, optional), fps, poses (per frame [qx, qy, qz, qw, tx, ty, tz],
//                  camera-to-world in ARKit axes), frameTimestamps (optional, s)
//   depth: depth/ or rgbd/ (or the export folder itself): N.exr, one channel, metres
//   colour: rgb/ or rgbd/ (or the export folder itself): N.jpg
// Frame N is poses[N]. ARKit's camera frame is x right, y up, z backwards (towards the viewer)
// and its world y up (against gravity), x and z horizontal; lintel wants the optical frame (x
// right, y down, z forward) and a z-up world (docs/formats.md), so
//   T_world_optical = R_zup_arkit * T_arkitworld_arkitcamera * R_arkitcamera_optical
// with R_arkitcamera_optical = diag(1, -1, -1) and R_zup_arkit taking ARKit (x, y, z) to
// (-z, -x, y): ARKit's -z (where the session started looking) becomes x, up becomes z. With
// the world's up known, the sensor pose is levelled (convert.hpp, SensorPoseOptions, rule 3).
// The depth camera is the colour camera at the depth resolution: K scaled by dw/w and dh/h.
#include <cmath>
#include <nlohmann/json.hpp>

#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"
#include "groundtruth/convert_writer.hpp"
#include "groundtruth/json_fields.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

struct Record3dMetadata {
  ConvertCamera color;                     // K, w, h
  int depth_width = 0, depth_height = 0;   // 0: not stated (then the first depth image's)
  std::vector<CameraPose> T_world_camera;  // optical frame, z-up world
  std::vector<double> t;
};

Eigen::Matrix3d arkit_to_z_up() {
  Eigen::Matrix3d R;
  R << 0, 0, -1, -1, 0, 0, 0, 1, 0;
  return R;
}

int positive_integer(const JsonFields& fields, const nlohmann::json& root, const char* key,
                     const std::string& meaning) {
  const std::int64_t value = fields.integer(fields.require(root, key, ""), key);
  if (value < 1 || value > 100000) fields.fail(key, "must be " + meaning + " in pixels (> 0)");
  return static_cast<int>(value);
}

Record3dMetadata read_metadata(const fs::path& file) {
  const nlohmann::json root = read_json_file(file, "(a Record3D export has metadata.json)");
  const JsonFields fields(file.string());
  if (!root.is_object()) fields.fail("", "must be a JSON object with K, w, h, fps and poses");
  Record3dMetadata meta;
  meta.color.width = positive_integer(fields, root, "w", "the colour image width");
  meta.color.height = positive_integer(fields, root, "h", "the colour image height");
  if (root.contains("dw")) meta.depth_width = positive_integer(fields, root, "dw", "a width");
  if (root.contains("dh")) meta.depth_height = positive_integer(fields, root, "dh", "a height");

  const nlohmann::json& K = fields.require(root, "K", "");
  if (!K.is_array() || K.size() != 9)
    fields.fail("K", "must be the 3x3 camera matrix as 9 numbers (column-major)");
  double k[9];
  for (std::size_t i = 0; i < 9; ++i) k[i] = fields.number(K[i], "K[" + std::to_string(i) + "]");
  // Column-major: [fx, 0, 0, s, fy, 0, cx, cy, 1].
  const auto zero = [&](double v) { return std::abs(v) <= 1e-9 * std::abs(k[0]); };
  if (!zero(k[2]) || !zero(k[5]) || std::abs(k[8] - 1) > 1e-9)
    fields.fail("K",
                "must be column-major [fx, 0, 0, 0, fy, 0, cx, cy, 1] (K[2] and K[5] 0, "
                "K[8] 1); a row-major K is refused rather than guessed at");
  if (!zero(k[1]) || !zero(k[3]))
    fields.fail("K", "has skew or off-diagonal terms (K[1], K[3]); lintel's camera has none");
  meta.color.fx = k[0];
  meta.color.fy = k[4];
  meta.color.cx = k[6];
  meta.color.cy = k[7];
  if (!(meta.color.fx > 0) || !(meta.color.fy > 0))
    fields.fail("K", "fx (K[0]) and fy (K[4]) must be > 0");

  const nlohmann::json& poses = fields.array(fields.require(root, "poses", ""), "poses");
  if (poses.empty()) fields.fail("poses", "is empty; the export holds no camera poses");
  const Eigen::Matrix3d R_zup_arkit = arkit_to_z_up();
  const Eigen::Matrix3d R_arkit_optical = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string path = "poses[" + std::to_string(i) + "]";
    if (!poses[i].is_array() || poses[i].size() != 7)
      fields.fail(path, "must be [qx, qy, qz, qw, tx, ty, tz]");
    double v[7];
    for (std::size_t j = 0; j < 7; ++j)
      v[j] = fields.number(poses[i][j], path + "[" + std::to_string(j) + "]");
    const CameraPose T_arkit = pose_from_xyz_quaternion({v[4], v[5], v[6]}, v[0], v[1], v[2], v[3],
                                                        file.string() + ": " + path + ": ");
    CameraPose T = CameraPose::Identity();
    T.linear() = R_zup_arkit * T_arkit.linear() * R_arkit_optical;
    T.translation() = R_zup_arkit * T_arkit.translation();
    meta.T_world_camera.push_back(T);
  }

  if (const nlohmann::json* stamps = fields.optional(root, "frameTimestamps")) {
    fields.array(*stamps, "frameTimestamps");
    if (stamps->size() != poses.size())
      fields.fail("frameTimestamps", "has " + std::to_string(stamps->size()) + " entries, poses " +
                                         std::to_string(poses.size()));
    for (std::size_t i = 0; i < stamps->size(); ++i)
      meta.t.push_back(fields.number((*stamps)[i], "frameTimestamps[" + std::to_string(i) + "]"));
    const double t0 = meta.t.front();  // the dataset's time starts at the first frame
    for (double& t : meta.t) t -= t0;
  } else {
    const double fps = fields.number(fields.require(root, "fps", ""), "fps");
    if (!(fps > 0)) fields.fail("fps", "must be > 0 frames per second");
    for (std::size_t i = 0; i < poses.size(); ++i) meta.t.push_back(static_cast<double>(i) / fps);
  }
  return meta;
}

struct ImageFolder {
  fs::path folder;
  std::vector<fs::path> files;
};

// The first of `folders` (below root; "" = root itself) holding files with `extensions`.
std::optional<ImageFolder> find_folder(const fs::path& root,
                                       const std::vector<std::string>& folders,
                                       const std::vector<std::string>& extensions) {
  for (const std::string& name : folders) {
    const fs::path folder = name.empty() ? root : root / name;
    if (!fs::is_directory(folder)) continue;
    std::vector<fs::path> files = list_files(folder, extensions);
    if (!files.empty()) return ImageFolder{folder, std::move(files)};
  }
  return std::nullopt;
}

// The depth camera: the colour camera scaled to the depth resolution, pixel centres kept
// (OpenCV convention: pixel u covers [u - 0.5, u + 0.5], so x_depth + 0.5 = s (x_colour + 0.5)).
ConvertCamera scaled_camera(const ConvertCamera& color, int width, int height,
                            const fs::path& metadata) {
  const double sx = static_cast<double>(width) / color.width;
  const double sy = static_cast<double>(height) / color.height;
  if (std::abs(sx - sy) > 0.01 * sx)
    throw ConvertError(metadata.string() + ": the depth images (" + std::to_string(width) + "x" +
                       std::to_string(height) + ") and the colour images (w x h = " +
                       std::to_string(color.width) + "x" + std::to_string(color.height) +
                       ") differ in aspect ratio; one of them is rotated or cropped");
  ConvertCamera depth = color;
  depth.fx = color.fx * sx;
  depth.fy = color.fy * sy;
  depth.cx = (color.cx + 0.5) * sx - 0.5;
  depth.cy = (color.cy + 0.5) * sy - 0.5;
  depth.width = width;
  depth.height = height;
  return depth;
}

}  // namespace

ConversionReport convert_record3d(const std::string& export_dir, const std::string& out_dir,
                                  const SensorPoseOptions& pose) {
  const fs::path root = export_dir;
  if (!fs::is_directory(root)) throw ConvertError(export_dir + ": no such folder");
  const fs::path metadata_json = root / "metadata.json";
  Record3dMetadata meta;
  try {
    meta = read_metadata(metadata_json);
  } catch (const EvalError& e) {  // JsonFields' field errors
    throw ConvertError(e.what());
  }
  std::optional<ImageFolder> depth_files = find_folder(root, {"depth", "rgbd", ""}, {".exr"});
  if (!depth_files) depth_files = find_folder(root, {"depth"}, {".png"});
  if (!depth_files)
    throw ConvertError(export_dir +
                       ": no depth images (.exr in depth/, rgbd/ or the folder "
                       "itself, or 16-bit .png in depth/)");
  std::optional<ImageFolder> color_files =
      find_folder(root, {"rgb", "rgbd", ""}, {".jpg", ".jpeg"});
  if (!color_files) color_files = find_folder(root, {"rgb"}, {".png"});
  if (!color_files)
    throw ConvertError(export_dir +
                       ": no colour images (.jpg in rgb/, rgbd/ or the folder itself)");
  const std::vector<NumberedFile> frames = number_files(depth_files->files);
  const ColorPairing color = pair_color_files(frames, color_files->files);

  // The depth size: as metadata.json states it, else the first depth image's.
  int depth_width = meta.depth_width, depth_height = meta.depth_height;
  if (depth_width == 0 || depth_height == 0) {
    const DepthImage first = read_depth_image(frames.front().file);
    depth_width = first.units.cols;
    depth_height = first.units.rows;
  }
  ConvertCamera depth_camera = scaled_camera(meta.color, depth_width, depth_height, metadata_json);

  DatasetWriter out(out_dir,
                    "converted from " + root.generic_string() + " by lintel convert record3d");
  out.set_depth_sensor("camera_depth_optical", depth_camera, 0.001);
  out.set_color_sensor("camera_color_optical", meta.color);
  for (const fs::path& file : color.unpaired)
    out.note_unassociated(file.string() + ": colour image without a depth image");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& [frame, file] = frames[i];
    if (frame < 0 || static_cast<std::size_t>(frame) >= meta.T_world_camera.size())
      throw ConvertError(file.string() + ": frame " + std::to_string(frame) + " has no pose (" +
                         metadata_json.string() + " has " +
                         std::to_string(meta.T_world_camera.size()) + " poses)");
    if (color.partner[i].empty()) {
      out.note_unassociated(file.string() + ": depth image without a colour image");
      continue;
    }
    const auto index = static_cast<std::size_t>(frame);
    out.add({frame, meta.t[index], file, color.partner[i], meta.T_world_camera[index]});
  }
  if (meta.T_world_camera.size() != frames.size())
    out.warn(metadata_json.string() + ": " + std::to_string(meta.T_world_camera.size()) +
             " poses for " + std::to_string(frames.size()) + " depth images");
  SensorPoseOptions levelled = pose;
  levelled.world_up = std::array<double, 3>{0, 0, 1};  // ARKit's gravity-aligned y, converted
  return out.commit(levelled, export_dir);
}

}  // namespace lintel::groundtruth
