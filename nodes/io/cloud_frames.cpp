#include "nodes/io/cloud_frames.hpp"

#include <algorithm>
#include <cctype>

#include "graph/node.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::io {
namespace fs = std::filesystem;

namespace {

bool has_pcd_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".pcd";
}

CloudInput from_dataset(const fs::path& folder, const std::string& sensor_name) {
  const Dataset dataset = read_dataset(folder);
  const SensorInfo* sensor = dataset.find_sensor(sensor_name);
  if (sensor == nullptr)
    throw graph::NodeError((folder / "sensor.yaml").string() + ": describes no sensor '" +
                           sensor_name + "'");
  if (sensor->on_arm)
    throw graph::NodeError((folder / "sensor.yaml").string() + ": sensor '" + sensor_name +
                           "' is on the arm (mount: arm); the cloud sources read sensors fixed "
                           "on the base only");
  CloudInput input;
  input.is_dataset = true;
  input.T_base_sensor = sensor->T_base_sensor;
  for (const DatasetFrame& row : dataset.frames) {
    CloudFrame frame;
    frame.frame = row.frame;
    frame.t = row.t;
    frame.T_world_base = row.T_world_base;
    const std::string& relative = row.file(sensor_name);
    if (relative.empty()) {
      frame.source = "frames.csv:" + std::to_string(row.csv_line);
      frame.missing_reason = (folder / "frames.csv").string() + ":" + std::to_string(row.csv_line) +
                             ": frame " + std::to_string(row.frame) + " has no " + sensor_name +
                             " file";
    } else {
      if (!has_pcd_extension(relative))
        throw graph::NodeError((folder / "frames.csv").string() + ":" +
                               std::to_string(row.csv_line) + ": " + sensor_name + " file '" +
                               relative +
                               "' is not a .pcd file; only PCD clouds can be read "
                               "(images need the OpenCV image nodes)");
      frame.file = folder / relative;
      frame.source = fs::path(relative).generic_string();
    }
    input.frames.push_back(std::move(frame));
  }
  return input;
}

CloudInput from_folder(const fs::path& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && has_pcd_extension(entry.path())) files.push_back(entry.path());
  }
  if (files.empty())
    throw graph::NodeError(folder.string() +
                           ": no .pcd files in this folder (and no frames.csv, "
                           "so it is not a dataset folder)");
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return a.filename().string() < b.filename().string();
  });
  CloudInput input;
  for (std::size_t i = 0; i < files.size(); ++i) {
    CloudFrame frame;
    frame.file = files[i];
    frame.source = files[i].filename().string();
    frame.frame = static_cast<std::int64_t>(i);
    input.frames.push_back(std::move(frame));
  }
  return input;
}

}  // namespace

CloudInput resolve_cloud_input(const std::string& path, const std::string& sensor,
                               const std::vector<double>& sensor_pose, InputKind kind) {
  if (path.empty()) throw graph::NodeError("no input given: pass --input PATH");
  const fs::path input_path(path);
  std::error_code ec;
  if (!fs::exists(input_path, ec)) throw graph::NodeError(path + ": input does not exist");

  CloudInput input;
  if (is_dataset_folder(input_path)) {
    input = from_dataset(input_path, sensor.empty() ? "cloud" : sensor);
  } else if (kind == InputKind::DatasetOnly) {
    throw graph::NodeError(path +
                           ": not a dataset folder (no frames.csv); see docs/formats.md, "
                           "or read bare PCD files with io.pcd_source");
  } else {
    if (!sensor.empty())
      throw graph::NodeError("sensor '" + sensor +
                             "' names a sensor of a dataset's sensor.yaml, "
                             "but " +
                             path +
                             " is not a dataset folder; give the sensor's pose "
                             "with sensor_pose instead");
    if (fs::is_directory(input_path, ec)) {
      input = from_folder(input_path);
    } else {
      if (!has_pcd_extension(input_path))
        throw graph::NodeError(path + ": not a .pcd file, a folder of them, or a dataset folder");
      CloudFrame frame;
      frame.file = input_path;
      frame.source = input_path.filename().string();
      input.frames.push_back(std::move(frame));
    }
  }
  if (!sensor_pose.empty()) input.T_base_sensor = pose_from_xyz_rpy_deg(sensor_pose);
  input.pose_from_viewpoint = !input.is_dataset && sensor_pose.empty();
  return input;
}

const CloudFrame* CloudFrameReader::next(graph::SourceContext& ctx, std::string_view cloud_port) {
  if (next_index_ >= input_.frames.size()) return nullptr;
  const CloudFrame& frame = input_.frames[next_index_++];
  ctx.frame().frame = frame.frame;
  ctx.frame().t = frame.t;
  ctx.frame().source = frame.source;
  if (frame.file.empty()) throw graph::NodeError(frame.missing_reason);
  if (input_.pose_from_viewpoint) {
    ctx.set_packet(cloud_port, load_pcd(frame.file, point_type_, &T_base_sensor_));
  } else {
    ctx.set_packet(cloud_port, load_pcd(frame.file, point_type_));
  }
  return &frame;
}

}  // namespace lintel::io
