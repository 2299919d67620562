#include "nodes/io/dataset.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "graph/parse.hpp"
#include "nodes/common/types.hpp"

namespace lintel::io {
namespace fs = std::filesystem;

namespace {

constexpr const char* kFormatName = "lintel-dataset";
constexpr int kFormatVersion = 1;
// Quaternions in frames.csv must be unit length to this tolerance; more than rounding
// error means the columns are probably in the wrong order (e.g. qw first).
constexpr double kQuaternionNormTolerance = 1e-3;

std::optional<std::size_t> sensor_index(const std::string& name) {
  for (std::size_t i = 0; i < kDatasetSensors.size(); ++i)
    if (name == kDatasetSensors[i]) return i;
  return std::nullopt;
}

std::string sensor_list() {
  std::string out;
  for (const char* name : kDatasetSensors) out += std::string(out.empty() ? "" : ", ") + name;
  return out;
}

// --- sensor.yaml -----------------------------------------------------------------------------

class YamlChecker {
 public:
  explicit YamlChecker(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    const YAML::Mark mark = node.Mark();
    std::string where = file_.string();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
    throw DatasetError(where + ": " + message);
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw DatasetError(file_.string() + ": " + message);
  }

  void expect_map(const YAML::Node& node, const std::string& what) const {
    if (!node.IsMap()) fail(node, what + " must be a mapping of key: value");
  }

  // Unknown keys are errors: a typo like `depth_scal` must not silently fall back to defaults.
  void only_keys(const YAML::Node& map, const std::set<std::string>& allowed,
                 const std::string& what) const {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (allowed.count(key) == 0) {
        std::string names;
        for (const auto& name : allowed) names += (names.empty() ? "" : ", ") + name;
        fail(it->first, "unknown key '" + key + "' in " + what + " (allowed: " + names + ")");
      }
    }
  }

  YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& what) const {
    const YAML::Node value = map[key];
    if (!value) fail(map, what + " is missing '" + key + "'");
    return value;
  }

  double number(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a number");
    const std::string& text = node.Scalar();
    const auto value = parse_finite(text);
    if (!value) fail(node, what + " must be a finite number, got '" + text + "'");
    return *value;
  }

  int integer(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be an integer");
    const std::string& text = node.Scalar();
    const auto value = parse_whole<int>(text);
    if (!value) fail(node, what + " must be an integer, got '" + text + "'");
    return *value;
  }

  std::vector<double> numbers(const YAML::Node& node, const std::string& what,
                              std::optional<std::size_t> size) const {
    if (!node.IsSequence()) fail(node, what + " must be a list of numbers");
    if (size && node.size() != *size)
      fail(node, what + " must have " + std::to_string(*size) + " numbers, got " +
                     std::to_string(node.size()));
    std::vector<double> values;
    for (std::size_t i = 0; i < node.size(); ++i)
      values.push_back(number(node[i], what + "[" + std::to_string(i) + "]"));
    return values;
  }

 private:
  fs::path file_;
};

Eigen::Isometry3d read_pose(const YamlChecker& check, const YAML::Node& node,
                            const std::string& what) {
  check.expect_map(node, what);
  check.only_keys(node, {"xyz", "rpy_deg"}, what);
  std::vector<double> xyz_rpy = check.numbers(check.require(node, "xyz", what), what + ".xyz", 3);
  const std::vector<double> rpy =
      check.numbers(check.require(node, "rpy_deg", what), what + ".rpy_deg", 3);
  xyz_rpy.insert(xyz_rpy.end(), rpy.begin(), rpy.end());
  return pose_from_xyz_rpy_deg(xyz_rpy);
}

CameraIntrinsics read_intrinsics(const YamlChecker& check, const YAML::Node& node,
                                 const std::string& what) {
  check.expect_map(node, what);
  check.only_keys(node, {"fx", "fy", "cx", "cy", "width", "height"}, what);
  CameraIntrinsics k;
  k.fx = check.number(check.require(node, "fx", what), what + ".fx");
  k.fy = check.number(check.require(node, "fy", what), what + ".fy");
  k.cx = check.number(check.require(node, "cx", what), what + ".cx");
  k.cy = check.number(check.require(node, "cy", what), what + ".cy");
  k.width = check.integer(check.require(node, "width", what), what + ".width");
  k.height = check.integer(check.require(node, "height", what), what + ".height");
  if (k.fx <= 0)
    check.fail(node["fx"], what + ".fx must be > 0 pixels, got " + node["fx"].Scalar());
  if (k.fy <= 0)
    check.fail(node["fy"], what + ".fy must be > 0 pixels, got " + node["fy"].Scalar());
  if (k.width <= 0)
    check.fail(node["width"], what + ".width must be > 0 pixels, got " + node["width"].Scalar());
  if (k.height <= 0)
    check.fail(node["height"], what + ".height must be > 0 pixels, got " + node["height"].Scalar());
  return k;
}

SensorInfo read_sensor(const YamlChecker& check, const std::string& name, const YAML::Node& node) {
  const std::string what = "sensor '" + name + "'";
  check.expect_map(node, what);
  const bool is_camera = name != "cloud";
  std::set<std::string> allowed = {"frame", "T_base_sensor", "intrinsics", "mount"};
  if (is_camera) allowed.insert("distortion");
  if (name == "depth") allowed.insert("depth_scale");
  if (name == "left" || name == "right") allowed.insert("baseline_m");
  check.only_keys(node, allowed, what);

  SensorInfo sensor;
  sensor.name = name;
  const YAML::Node frame = check.require(node, "frame", what);
  if (!frame.IsScalar() || frame.Scalar().empty())
    check.fail(frame, what + ".frame must be a frame name");
  sensor.frame = frame.Scalar();
  sensor.T_base_sensor =
      read_pose(check, check.require(node, "T_base_sensor", what), what + ".T_base_sensor");
  if (const YAML::Node mount = node["mount"]) {
    if (!mount.IsScalar() || (mount.Scalar() != "base" && mount.Scalar() != "arm"))
      check.fail(mount, what +
                            ".mount must be 'base' or 'arm' (T_base_sensor is then T_ee_sensor "
                            "and robot_poses.csv gives T_base_ee per frame)");
    sensor.on_arm = mount.Scalar() == "arm";
  }
  if (node["intrinsics"]) {
    sensor.intrinsics = read_intrinsics(check, node["intrinsics"], what + ".intrinsics");
  } else if (is_camera) {
    check.fail(node, what + " is a camera and needs 'intrinsics' {fx, fy, cx, cy, width, height}");
  }
  if (name == "depth") {
    const double scale =
        check.number(check.require(node, "depth_scale", what), what + ".depth_scale");
    if (scale <= 0)
      check.fail(node["depth_scale"], what + ".depth_scale must be > 0 metres per unit");
    sensor.depth_scale = scale;
  }
  if (node["distortion"]) {
    sensor.distortion = check.numbers(node["distortion"], what + ".distortion", std::nullopt);
    const std::size_t n = sensor.distortion.size();
    if (n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
      check.fail(node["distortion"], what +
                                         ".distortion must have 4, 5, 8, 12 or 14 numbers "
                                         "(OpenCV order k1 k2 p1 p2 [k3 ...]), got " +
                                         std::to_string(n));
  }
  if (node["baseline_m"]) {
    const double baseline = check.number(node["baseline_m"], what + ".baseline_m");
    if (baseline <= 0) check.fail(node["baseline_m"], what + ".baseline_m must be > 0 metres");
    sensor.baseline_m = baseline;
  }
  return sensor;
}

// --- frames.csv ------------------------------------------------------------------------------

const std::vector<std::string> kFrameColumns = {"frame", "t",    "cloud", "depth",
                                                "color", "left", "right"};
const std::vector<std::string> kOdometryColumns = {"x", "y", "z", "qx", "qy", "qz", "qw"};

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t");
  return std::string(text.substr(first, last - first + 1));
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    cells.push_back(trim(std::string_view(line).substr(
        start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ",") + name;
  return out;
}

class CsvLine {
 public:
  CsvLine(const fs::path& file, int line) : where_(file.string() + ":" + std::to_string(line)) {}
  [[noreturn]] void fail(const std::string& message) const {
    throw DatasetError(where_ + ": " + message);
  }
  double number(const std::string& cell, const std::string& column) const {
    const auto value = parse_finite(cell);
    if (!value) fail("column '" + column + "' must be a finite number, got '" + cell + "'");
    return *value;
  }
  std::int64_t frame_number(const std::string& cell) const {
    if (cell.empty()) fail("frame number is missing");
    const auto value = parse_whole<std::int64_t>(cell);
    if (!value || *value < 0) fail("frame number must be an integer >= 0, got '" + cell + "'");
    return *value;
  }

 private:
  std::string where_;
};

std::optional<Eigen::Isometry3d> read_odometry(const CsvLine& where,
                                               const std::vector<std::string>& cells,
                                               std::size_t first) {
  std::size_t given = 0;
  for (std::size_t i = 0; i < kOdometryColumns.size(); ++i)
    given += cells[first + i].empty() ? 0 : 1;
  if (given == 0) return std::nullopt;  // this frame has no odometry
  if (given != kOdometryColumns.size())
    where.fail("odometry columns x,y,z,qx,qy,qz,qw must be all given or all empty");
  double v[7];
  for (std::size_t i = 0; i < kOdometryColumns.size(); ++i)
    v[i] = where.number(cells[first + i], kOdometryColumns[i]);
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);  // Eigen's constructor takes w first
  if (std::fabs(q.norm() - 1.0) > kQuaternionNormTolerance)
    where.fail("quaternion (qx,qy,qz,qw) must have unit length, its norm is " +
               std::to_string(q.norm()));
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

// robot_poses.csv: frame,x,y,z,qx,qy,qz,qw (T_base_ee, metres), one row per frame.
std::map<std::int64_t, Eigen::Isometry3d> read_robot_poses_csv(const fs::path& file) {
  std::ifstream in(file);
  if (!in)
    throw DatasetError(file.string() +
                       ": cannot open (a sensor with mount: arm needs T_base_ee per frame here)");
  std::string text;
  int line_number = 0;
  std::vector<std::string> header = {"frame"};
  header.insert(header.end(), kOdometryColumns.begin(), kOdometryColumns.end());
  std::map<std::int64_t, Eigen::Isometry3d> poses;
  while (std::getline(in, text)) {
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (trim(text).empty()) continue;
    const CsvLine where(file, line_number);
    const std::vector<std::string> cells = split_csv(text);
    if (line_number == 1) {
      if (cells != header) where.fail("header must be '" + join(header) + "', got '" + text + "'");
      continue;
    }
    if (cells.size() != header.size())
      where.fail("expected " + std::to_string(header.size()) + " cells, got " +
                 std::to_string(cells.size()));
    const std::int64_t frame = where.frame_number(cells[0]);
    const auto pose = read_odometry(where, cells, 1);
    if (!pose) where.fail("the pose of frame " + cells[0] + " is empty");
    if (pose->translation().norm() > 10)
      where.fail("T_base_ee is " + std::to_string(pose->translation().norm()) +
                 " m from the base: translations must be metres");
    if (!poses.emplace(frame, *pose).second) where.fail("frame " + cells[0] + " appears twice");
  }
  if (line_number == 0) throw DatasetError(file.string() + ":1: empty file, expected a header");
  return poses;
}

}  // namespace

Eigen::Isometry3d sensor_pose_at(const SensorInfo& sensor, const DatasetFrame& frame) {
  if (!sensor.on_arm) return sensor.T_base_sensor;
  if (!frame.T_base_ee)
    throw std::logic_error("sensor '" + sensor.name + "' is on the arm but frame " +
                           std::to_string(frame.frame) + " has no T_base_ee");
  return *frame.T_base_ee * sensor.T_base_sensor;
}

const std::string& DatasetFrame::file(const std::string& sensor) const {
  const auto index = sensor_index(sensor);
  if (!index) throw std::logic_error("no dataset sensor column '" + sensor + "'");
  return files[*index];
}

const SensorInfo* Dataset::find_sensor(const std::string& name) const {
  const auto it = sensors.find(name);
  return it == sensors.end() ? nullptr : &it->second;
}

bool is_dataset_folder(const fs::path& folder) {
  std::error_code ec;
  return fs::is_directory(folder, ec) && fs::is_regular_file(folder / "frames.csv", ec);
}

std::map<std::string, SensorInfo> read_sensor_yaml(const fs::path& file) {
  const YamlChecker check(file);
  if (!fs::is_regular_file(file)) check.fail("file not found (a dataset folder needs sensor.yaml)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw DatasetError(file.string() + ":" + std::to_string(e.mark.line + 1) +
                       ": not valid YAML: " + e.msg);
  }
  check.expect_map(root, "sensor.yaml");
  check.only_keys(root, {"format", "version", "description", "sensors"}, "sensor.yaml");

  const YAML::Node format = check.require(root, "format", "sensor.yaml");
  if (!format.IsScalar() || format.Scalar() != kFormatName)
    check.fail(format, std::string("format must be '") + kFormatName + "', got '" +
                           (format.IsScalar() ? format.Scalar() : "?") + "'");
  const YAML::Node version = check.require(root, "version", "sensor.yaml");
  const int version_number = check.integer(version, "version");
  if (version_number != kFormatVersion)
    check.fail(version, "unsupported version " + std::to_string(version_number) +
                            " (this build reads version " + std::to_string(kFormatVersion) + ")");

  const YAML::Node sensors_node = check.require(root, "sensors", "sensor.yaml");
  check.expect_map(sensors_node, "sensors");
  std::map<std::string, SensorInfo> sensors;
  for (auto it = sensors_node.begin(); it != sensors_node.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (!sensor_index(name))
      check.fail(it->first, "unknown sensor '" + name + "' (allowed: " + sensor_list() + ")");
    sensors[name] = read_sensor(check, name, it->second);
  }
  if (sensors.empty()) check.fail(sensors_node, "sensors is empty; describe at least one sensor");
  return sensors;
}

std::vector<DatasetFrame> read_frames_csv(const fs::path& file, const fs::path& root,
                                          bool* has_odometry) {
  std::ifstream in(file);
  if (!in) throw DatasetError(file.string() + ": cannot open (a dataset folder needs frames.csv)");

  std::string text;
  int line_number = 0;
  const auto next_line = [&]() -> bool {
    if (!std::getline(in, text)) return false;
    ++line_number;
    if (!text.empty() && text.back() == '\r') text.pop_back();  // files written on Windows
    return true;
  };
  if (!next_line()) throw DatasetError(file.string() + ":1: empty file, expected a header");

  std::vector<std::string> with_odometry = kFrameColumns;
  with_odometry.insert(with_odometry.end(), kOdometryColumns.begin(), kOdometryColumns.end());
  const std::vector<std::string> header = split_csv(text);
  const bool odometry = header == with_odometry;
  if (!odometry && header != kFrameColumns)
    CsvLine(file, 1).fail("header must be '" + join(kFrameColumns) + "' or '" +
                          join(with_odometry) + "', got '" + text + "'");
  if (has_odometry != nullptr) *has_odometry = odometry;

  std::vector<DatasetFrame> frames;
  std::map<std::int64_t, int> line_of_frame;
  while (next_line()) {
    if (trim(text).empty()) continue;  // tolerate a trailing blank line
    const CsvLine where(file, line_number);
    const std::vector<std::string> cells = split_csv(text);
    if (cells.size() != header.size())
      where.fail("expected " + std::to_string(header.size()) + " cells, got " +
                 std::to_string(cells.size()));

    DatasetFrame frame;
    frame.csv_line = line_number;
    frame.frame = where.frame_number(cells[0]);
    if (const auto seen = line_of_frame.find(frame.frame); seen != line_of_frame.end())
      where.fail("frame " + std::to_string(frame.frame) + " appears twice (first on line " +
                 std::to_string(seen->second) + ")");
    if (!frames.empty() && frame.frame < frames.back().frame)
      where.fail("frame " + std::to_string(frame.frame) + " comes after frame " +
                 std::to_string(frames.back().frame) + "; frame numbers must increase");
    line_of_frame[frame.frame] = line_number;
    frame.t = where.number(cells[1], "t");
    if (!frames.empty() && frame.t < frames.back().t)
      where.fail("t = " + cells[1] +
                 " s is earlier than the previous frame's t; time must not "
                 "go backwards");
    for (std::size_t i = 0; i < kDatasetSensors.size(); ++i) {
      const std::string& relative = cells[2 + i];
      if (relative.empty()) continue;
      if (fs::path(relative).is_absolute())
        where.fail(std::string(kDatasetSensors[i]) + " file '" + relative +
                   "' must be relative to the dataset folder");
      if (!fs::is_regular_file(root / relative))
        where.fail(std::string(kDatasetSensors[i]) + " file '" + relative +
                   "' does not exist (looked for " + (root / relative).string() + ")");
      frame.files[i] = relative;
    }
    if (odometry) frame.T_world_base = read_odometry(where, cells, kFrameColumns.size());
    frames.push_back(std::move(frame));
  }
  if (frames.empty())
    throw DatasetError(file.string() + ":" + std::to_string(line_number) +
                       ": no frames after the header");
  return frames;
}

Dataset read_dataset(const fs::path& folder) {
  if (!fs::is_directory(folder))
    throw DatasetError(folder.string() + ": dataset folder does not exist");
  Dataset dataset;
  dataset.root = folder;
  dataset.sensors = read_sensor_yaml(folder / "sensor.yaml");
  const fs::path csv = folder / "frames.csv";
  dataset.frames = read_frames_csv(csv, folder, &dataset.has_odometry);
  // Every file column in use needs its sensor described: a cloud without T_base_sensor
  // would silently be taken as already in the base frame.
  for (const auto& frame : dataset.frames) {
    for (std::size_t i = 0; i < kDatasetSensors.size(); ++i) {
      if (!frame.files[i].empty() && dataset.sensors.count(kDatasetSensors[i]) == 0)
        throw DatasetError(csv.string() + ":" + std::to_string(frame.csv_line) + ": column '" +
                           kDatasetSensors[i] + "' names a file but " +
                           (folder / "sensor.yaml").string() + " describes no '" +
                           kDatasetSensors[i] + "' sensor");
    }
  }
  if (std::any_of(dataset.sensors.begin(), dataset.sensors.end(),
                  [](const auto& entry) { return entry.second.on_arm; })) {
    const fs::path poses_file = folder / "robot_poses.csv";
    const auto poses = read_robot_poses_csv(poses_file);
    for (DatasetFrame& frame : dataset.frames) {
      const auto it = poses.find(frame.frame);
      if (it == poses.end())
        throw DatasetError(poses_file.string() + ": no T_base_ee for frame " +
                           std::to_string(frame.frame) + " (" + csv.string() + ":" +
                           std::to_string(frame.csv_line) +
                           "), which a sensor with mount: arm needs");
      frame.T_base_ee = it->second;
    }
  }
  return dataset;
}

}  // namespace lintel::io
