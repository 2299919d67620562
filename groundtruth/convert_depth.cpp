// convert_depth_folder: depth images + intrinsics + camera poses -> dataset folder with a
// `depth` sensor and odometry. Poses are T_world_camera of the recording; the dataset's
// odometry is T_world_base with the world re-based to the first frame's base (formats.md:
// "world frame = base frame at the first frame"): T_world_base_k = (C_0 B^-1)^-1 C_k B^-1 with
// C_k the camera pose and B = T_base_sensor.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "groundtruth/box_truth.hpp"
#include "groundtruth/convert.hpp"
#include "groundtruth/convert_common.hpp"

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

double parse_number(const std::string& cell, const std::string& where) {
  char* end = nullptr;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || end != cell.c_str() + cell.size() || !std::isfinite(value))
    throw ConvertError(where + "'" + cell + "' is not a number");
  return value;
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
    const Eigen::Quaterniond q(v[8], v[5], v[6], v[7]);
    if (std::abs(q.norm() - 1.0) > 1e-3)
      throw ConvertError(where + "quaternion qx qy qz qw is not unit length (norm " +
                         std::to_string(q.norm()) + ")");
    Pose pose;
    pose.t = v[1];
    pose.line = number;
    pose.T_world_camera.linear() = q.normalized().toRotationMatrix();
    pose.T_world_camera.translation() = Eigen::Vector3d(v[2], v[3], v[4]);
    if (!poses.emplace(static_cast<std::int64_t>(v[0]), pose).second)
      throw ConvertError(where + "frame " + cells[0] + " appears twice");
  }
  return poses;
}

bool all_digits(const std::string& text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

std::string csv_pose(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  std::string out;
  for (double v : {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(),
                   q.z(), q.w()}) {
    out += ',';
    out += format_number(std::abs(v) < 1e-15 ? 0.0 : v);
  }
  return out;
}

// The depth channel of a float EXR as OpenCV decodes it. A one-channel EXR comes back with one
// channel when the channel is named Y, but as three (BGR) when it is named R, G or B (Record3D
// writes R), with the missing channels zero and the data in the channel of its name; a fourth
// channel is alpha. So: the one colour channel that holds data, or any when they all hold the
// same. Different data in several colour channels is a colour image, not depth: refused.
cv::Mat depth_channel(const cv::Mat& image, const fs::path& file) {
  if (image.channels() == 1) return image;
  if (image.channels() != 3 && image.channels() != 4)
    throw ConvertError(file.string() + ": EXR with " + std::to_string(image.channels()) +
                       " channels; depth is one channel in metres");
  std::vector<cv::Mat> channels;
  cv::split(image, channels);
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    for (int r = 0; r < a.rows; ++r)
      for (int k = 0; k < a.cols; ++k) {
        const float x = a.at<float>(r, k), y = b.at<float>(r, k);
        if (x != y && !(std::isnan(x) && std::isnan(y))) return false;
      }
    return true;
  };
  std::vector<int> with_data;
  for (int c = 0; c < 3; ++c)
    if (cv::countNonZero(channels[static_cast<std::size_t>(c)]) > 0)  // NaN counts as data
      with_data.push_back(c);
  if (with_data.empty()) return channels[0];
  for (std::size_t i = 1; i < with_data.size(); ++i)
    if (!same(channels[static_cast<std::size_t>(with_data[0])],
              channels[static_cast<std::size_t>(with_data[i])]))
      throw ConvertError(file.string() +
                         ": EXR whose colour channels hold different data (a colour image?); "
                         "depth is one channel in metres");
  return channels[static_cast<std::size_t>(with_data[0])];
}

}  // namespace

DepthConversion convert_depth_folder(const std::string& depth_dir,
                                     const std::string& intrinsics_yaml,
                                     const std::string& poses_csv, const std::string& out_dir) {
  DepthConversion result;
  // OpenCV reads EXR only when this is set before its first EXR use.
  ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  if (!fs::is_directory(depth_dir)) throw ConvertError(depth_dir + ": no such folder");
  if (intrinsics_yaml.empty()) throw ConvertError("depth conversion needs an intrinsics YAML file");
  std::vector<fs::path> files;
  for (const fs::path& f : list_images(depth_dir)) {
    std::string ext = f.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png" || ext == ".exr") files.push_back(f);
  }
  if (files.empty()) throw ConvertError(depth_dir + ": holds no depth images (.png, .exr)");
  ConvertCamera camera = read_convert_intrinsics(intrinsics_yaml);
  const std::map<std::int64_t, Pose> poses = read_poses(poses_csv);

  // Frame numbers: the file stems when they are all numbers, else the order of the names.
  const bool numbered = std::all_of(
      files.begin(), files.end(), [](const fs::path& f) { return all_digits(f.stem().string()); });
  std::vector<std::pair<std::int64_t, fs::path>> frames;
  for (std::size_t i = 0; i < files.size(); ++i)
    frames.emplace_back(
        numbered ? std::stoll(files[i].stem().string()) : static_cast<std::int64_t>(i), files[i]);
  std::sort(frames.begin(), frames.end());
  for (std::size_t i = 1; i < frames.size(); ++i)
    if (frames[i].first == frames[i - 1].first)
      throw ConvertError(frames[i].second.string() + ": frame " + std::to_string(frames[i].first) +
                         " is also " + frames[i - 1].second.string());

  PartialFolder out(out_dir);
  fs::create_directories(out.path() / "depth");
  const Eigen::Isometry3d T_sensor_base = camera.T_base_sensor().inverse();
  std::optional<Eigen::Isometry3d> T_first_world;
  std::string csv = "frame,t,cloud,depth,color,left,right,x,y,z,qx,qy,qz,qw\n";
  double last_t = -INFINITY;
  bool any_exr = false, any_png = false;
  for (const auto& [frame, file] : frames) {
    const auto pose = poses.find(frame);
    if (pose == poses.end())
      throw ConvertError(file.string() + ": frame " + std::to_string(frame) + " has no row in " +
                         poses_csv);
    if (pose->second.t < last_t)
      throw ConvertError(poses_csv + ":" + std::to_string(pose->second.line) +
                         ": t goes backwards");
    last_t = pose->second.t;
    const cv::Mat depth = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (depth.empty()) throw ConvertError(file.string() + ": cannot read the depth image");
    if (camera.width == 0) {
      camera.width = depth.cols;
      camera.height = depth.rows;
    }
    if (depth.cols != camera.width || depth.rows != camera.height)
      throw ConvertError(file.string() + ": is " + std::to_string(depth.cols) + "x" +
                         std::to_string(depth.rows) + ", the intrinsics say " +
                         std::to_string(camera.width) + "x" + std::to_string(camera.height));
    const std::string name = frame_file_name(frame, ".png");
    if (depth.type() == CV_16UC1) {
      any_png = true;
      if (cv::countNonZero(depth) == 0) {
        result.dropped.push_back(file.string());
        continue;
      }
      fs::copy_file(file, out.path() / "depth" / name);
    } else if (depth.depth() == CV_32F) {
      // Metres -> uint16 millimetres; no return (NaN, <= 0) and beyond 65.535 m become 0.
      any_exr = true;
      const cv::Mat metres = depth_channel(depth, file);
      cv::Mat mm(metres.size(), CV_16UC1);
      for (int r = 0; r < metres.rows; ++r)
        for (int c = 0; c < metres.cols; ++c) {
          const float m = metres.at<float>(r, c);
          mm.at<std::uint16_t>(r, c) = std::isfinite(m) && m > 0 && m * 1000.0 <= 65535.0
                                           ? static_cast<std::uint16_t>(std::lround(m * 1000.0))
                                           : 0;
        }
      if (cv::countNonZero(mm) == 0) {
        result.dropped.push_back(file.string());
        continue;
      }
      if (!cv::imwrite((out.path() / "depth" / name).string(), mm))
        throw ConvertError((out.path() / "depth" / name).string() + ": cannot write");
    } else {
      throw ConvertError(file.string() +
                         ": depth must be a 16-bit single-channel PNG or a 32-bit float EXR");
    }
    const Eigen::Isometry3d T_world_base = pose->second.T_world_camera * T_sensor_base;
    if (!T_first_world) T_first_world = T_world_base.inverse();
    csv += std::to_string(frame) + "," + format_number(pose->second.t) + ",,depth/" + name + ",,,";
    csv += csv_pose(*T_first_world * T_world_base) + "\n";
    ++result.written;
  }
  if (result.written == 0)
    throw ConvertError(
        depth_dir + ": none of the " + std::to_string(frames.size()) +
        " depth images holds a valid depth value (all zero, NaN or beyond 65.535 m)");
  if (any_exr && any_png) throw ConvertError(depth_dir + ": mixes PNG and EXR depth images");
  if (any_exr && camera.depth_scale && *camera.depth_scale != 0.001)
    throw ConvertError(intrinsics_yaml +
                       ": depth_scale applies to PNG depth; EXR is in metres and is written in mm");
  if (any_exr || !camera.depth_scale) camera.depth_scale = 0.001;
  {
    std::ofstream file(out.path() / "frames.csv");
    file << csv;
    if (!file) throw ConvertError((out.path() / "frames.csv").string() + ": cannot write");
  }
  write_sensor_yaml(
      out.path() / "sensor.yaml", "depth",
      camera.frame.empty() ? "camera_depth_optical" : camera.frame, camera,
      "converted from " + fs::path(depth_dir).generic_string() + " by lintel convert depth");
  out.commit();
  return result;
}

}  // namespace lintel::groundtruth
