// convert_depth_folder: depth images + intrinsics + camera poses (+ colour images) -> dataset
// folder with a `depth` (and `color`) sensor and odometry. Poses are T_world_camera of the
// recording in the optical frame; DatasetWriter (convert_writer.hpp) re-bases them to the
// first written frame's base.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"
#include "groundtruth/convert_writer.hpp"

namespace lintel::groundtruth {
namespace fs = std::filesystem;

namespace {

struct Pose {
  double t = 0;
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();
  int line = 0;
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  for (std::string cell; std::getline(stream, cell, ',');) {
    const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::map<std::int64_t, Pose> read_poses(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConvertError(file.string() + ": cannot open the poses file");
  std::string line;
  if (!std::getline(in, line) ||
      split_csv(line) !=
          std::vector<std::string>{"frame", "t", "x", "y", "z", "qx", "qy", "qz", "qw"})
    throw ConvertError(file.string() + ":1: header must be exactly frame,t,x,y,z,qx,qy,qz,qw");
  std::map<std::int64_t, Pose> poses;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() != 9)
      throw ConvertError(where + "expected 9 cells, found " + std::to_string(cells.size()));
    double v[9];
    for (int i = 0; i < 9; ++i) v[i] = parse_number(cells[i], where);
    if (v[0] < 0 || v[0] != std::floor(v[0]))
      throw ConvertError(where + "frame must be an integer >= 0");
    Pose pose;
    pose.t = v[1];
    pose.line = number;
    pose.T_world_camera =
        pose_from_xyz_quaternion({v[2], v[3], v[4]}, v[5], v[6], v[7], v[8], where);
    if (!poses.emplace(static_cast<std::int64_t>(v[0]), pose).second)
      throw ConvertError(where + "frame " + cells[0] + " appears twice");
  }
  return poses;
}

}  // namespace

ConversionReport convert_depth_folder(const DepthFolderInput& input, const std::string& out_dir,
                                      const SensorPoseOptions& pose) {
  const std::string& depth_dir = input.depth_dir;
  if (!fs::is_directory(depth_dir)) throw ConvertError(depth_dir + ": no such folder");
  if (input.intrinsics_yaml.empty())
    throw ConvertError("depth conversion needs an intrinsics YAML file");
  const std::vector<NumberedFile> frames = number_files(list_files(depth_dir, {".png", ".exr"}));
  if (frames.empty()) throw ConvertError(depth_dir + ": holds no depth images (.png, .exr)");
  const ConvertCamera camera = read_convert_intrinsics(input.intrinsics_yaml);
  const std::map<std::int64_t, Pose> poses = read_poses(input.poses_csv);
  ColorPairing color;
  if (!input.color_dir.empty()) {
    if (!fs::is_directory(input.color_dir))
      throw ConvertError(input.color_dir + ": no such folder");
    const std::vector<fs::path> images = list_files(input.color_dir, {".png", ".jpg", ".jpeg"});
    if (images.empty())
      throw ConvertError(input.color_dir + ": holds no colour images (.png, .jpg, .jpeg)");
    color = pair_color_files(frames, images);
  }

  DatasetWriter out(out_dir, "converted from " + fs::path(depth_dir).generic_string() +
                                 " by lintel convert depth");
  out.set_depth_sensor(camera.frame.empty() ? "camera_depth_optical" : camera.frame, camera, 0.001);
  if (!input.color_dir.empty()) {
    const ConvertCamera color_camera = input.color_intrinsics_yaml.empty()
                                           ? camera
                                           : read_convert_intrinsics(input.color_intrinsics_yaml);
    out.set_color_sensor(color_camera.frame.empty() || input.color_intrinsics_yaml.empty()
                             ? "camera_color_optical"
                             : color_camera.frame,
                         color_camera);
    for (const fs::path& file : color.unpaired)
      out.note_unassociated(file.string() + ": colour image without a depth image");
  }
  double last_t = -INFINITY;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto& [frame, file] = frames[i];
    const auto found = poses.find(frame);
    if (found == poses.end())
      throw ConvertError(file.string() + ": frame " + std::to_string(frame) + " has no row in " +
                         input.poses_csv);
    if (found->second.t < last_t)
      throw ConvertError(input.poses_csv + ":" + std::to_string(found->second.line) +
                         ": t goes backwards");
    last_t = found->second.t;
    DatasetWriter::Frame row{frame, found->second.t, file, {}, found->second.T_world_camera};
    if (!input.color_dir.empty()) {
      row.color = color.partner[i];
      if (row.color.empty()) {
        out.note_unassociated(file.string() + ": depth image without a colour image");
        continue;
      }
    }
    out.add(row);
  }
  return out.commit(pose, depth_dir);
}

}  // namespace lintel::groundtruth
