#include "nodes/io/image_frames.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"

namespace lintel::io {
namespace fs = std::filesystem;

namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string csv_where(const fs::path& folder, int line) {
  std::string where = (folder / "frames.csv").string();
  where += ":";
  where += std::to_string(line);
  return where;
}

ImageInput from_dataset(const fs::path& folder, const std::vector<std::string>& sensors) {
  const Dataset dataset = read_dataset(folder);
  ImageInput input;
  input.is_dataset = true;
  input.root = dataset.root;
  for (const std::string& name : sensors) {
    const SensorInfo* sensor = dataset.find_sensor(name);
    if (sensor == nullptr)
      throw graph::NodeError((folder / "sensor.yaml").string() + ": describes no sensor '" + name +
                             "' (this source reads " + (sensors.size() == 1 ? "it" : "them") +
                             "; set `sensor` to a camera of the dataset)");
    input.cameras.push_back(camera_from_sensor(*sensor));
    input.sensors.push_back(*sensor);
  }
  for (const DatasetFrame& row : dataset.frames) {
    ImageFrame frame;
    frame.frame = row.frame;
    frame.t = row.t;
    frame.T_world_base = row.T_world_base;
    frame.T_base_ee = row.T_base_ee;
    for (const std::string& name : sensors) {
      const std::string& relative = row.file(name);
      if (relative.empty()) {
        frame.files.emplace_back();
        if (frame.missing_reason.empty()) {
          frame.missing_reason = csv_where(folder, row.csv_line);
          frame.missing_reason += ": frame " + std::to_string(row.frame);
          frame.missing_reason += " has no " + name + " file";
        }
        continue;
      }
      if (!has_image_extension(relative))
        throw graph::NodeError(csv_where(folder, row.csv_line) + ": " + name + " file '" +
                               relative + "' is not an image file (.png, .jpg, ...)");
      frame.files.push_back(folder / relative);
      if (frame.source.empty()) frame.source = fs::path(relative).generic_string();
    }
    if (frame.source.empty()) frame.source = "frames.csv:" + std::to_string(row.csv_line);
    input.frames.push_back(std::move(frame));
  }
  if (input.frames.empty())
    throw graph::NodeError((folder / "frames.csv").string() + ": the dataset has no frames");
  return input;
}

ImageInput from_photos(const fs::path& path) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    for (const auto& entry : fs::directory_iterator(path)) {
      if (entry.is_regular_file() && has_image_extension(entry.path()))
        files.push_back(entry.path());
    }
    if (files.empty())
      throw graph::NodeError(path.string() +
                             ": no image files (.png, .jpg, ...) in this folder, and no "
                             "frames.csv, so it is not a dataset folder either");
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      return a.filename().string() < b.filename().string();
    });
  } else {
    if (!has_image_extension(path))
      throw graph::NodeError(path.string() +
                             ": not an image file (.png, .jpg, ...), a folder of images, or a "
                             "dataset folder");
    files.push_back(path);
  }
  ImageInput input;
  input.cameras.emplace_back();  // photos: intrinsics unknown
  for (std::size_t i = 0; i < files.size(); ++i) {
    ImageFrame frame;
    frame.files = {files[i]};
    frame.source = files[i].filename().string();
    frame.frame = static_cast<std::int64_t>(i);
    input.frames.push_back(std::move(frame));
  }
  return input;
}

}  // namespace

bool has_image_extension(const fs::path& file) {
  static const std::array<const char*, 8> kExtensions = {".png", ".jpg",  ".jpeg", ".bmp",
                                                         ".tif", ".tiff", ".pgm",  ".ppm"};
  const std::string ext = lower(file.extension().string());
  return std::any_of(kExtensions.begin(), kExtensions.end(),
                     [&](const char* known) { return ext == known; });
}

std::shared_ptr<const Camera> camera_at(const std::shared_ptr<const Camera>& fixed,
                                        const SensorInfo& sensor, const ImageFrame& frame,
                                        bool pinned) {
  if (pinned || !sensor.on_arm || !frame.T_base_ee) return fixed;
  Camera moved = *fixed;
  moved.T_base_camera = *frame.T_base_ee * sensor.T_base_sensor;
  return std::make_shared<const Camera>(std::move(moved));
}

Camera camera_from_sensor(const SensorInfo& sensor) {
  if (!sensor.intrinsics)
    throw graph::NodeError("sensor '" + sensor.name + "' has no intrinsics in sensor.yaml");
  Camera camera;
  camera.fx = sensor.intrinsics->fx;
  camera.fy = sensor.intrinsics->fy;
  camera.cx = sensor.intrinsics->cx;
  camera.cy = sensor.intrinsics->cy;
  camera.width = sensor.intrinsics->width;
  camera.height = sensor.intrinsics->height;
  camera.distortion = sensor.distortion;
  camera.T_base_camera = sensor.T_base_sensor;
  camera.known = true;
  return camera;
}

ImageInput resolve_image_input(const std::string& path, const std::vector<std::string>& sensors,
                               bool allow_photos) {
  if (path.empty()) throw graph::NodeError("no input given: pass --input PATH");
  const fs::path input_path(path);
  std::error_code ec;
  if (!fs::exists(input_path, ec)) throw graph::NodeError(path + ": input does not exist");
  if (is_dataset_folder(input_path)) return from_dataset(input_path, sensors);
  if (!allow_photos || sensors.size() != 1)
    throw graph::NodeError(path +
                           ": not a dataset folder (no frames.csv); stereo pairs and calibrated "
                           "cameras are read from dataset folders (docs/formats.md)");
  return from_photos(input_path);
}

const ImageFrame* ImageFrameReader::next(graph::SourceContext& ctx) {
  if (next_index_ >= input_.frames.size()) return nullptr;
  const ImageFrame& frame = input_.frames[next_index_++];
  ctx.frame().frame = frame.frame;
  ctx.frame().t = frame.t;
  ctx.frame().source = frame.source;
  if (!frame.missing_reason.empty()) throw graph::NodeError(frame.missing_reason);
  return &frame;
}

std::shared_ptr<const Pose> ImageFrameReader::odometry(const ImageFrame& frame) const {
  return frame.T_world_base ? std::make_shared<const Pose>(Pose{*frame.T_world_base}) : identity_;
}

cv::Mat read_image_file(const fs::path& file, const Camera& expected, const ImageKind& kind) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw graph::NodeError(file.string() + ": file does not exist");
  cv::Mat raw;
  try {
    raw = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw graph::NodeError(file.string() + ": cannot decode the " + kind.noun + " (" + e.what() +
                           ")");
  }
  if (raw.empty())
    throw graph::NodeError(file.string() + ": cannot decode the " + kind.noun +
                           " (corrupt, truncated or not an image)");
  if (expected.known && (raw.cols != expected.width || raw.rows != expected.height)) {
    std::string message = file.string() + ": " + kind.noun + " is ";
    message += std::to_string(raw.cols) + "x" + std::to_string(raw.rows);
    message += " but sensor.yaml's " + kind.intrinsics + " say ";
    message += std::to_string(expected.width) + "x" + std::to_string(expected.height);
    throw graph::NodeError(message);
  }
  return raw;
}

cv::Mat read_bgr_image(const fs::path& file, const Camera& expected) {
  const cv::Mat raw = read_image_file(file, expected, {"image", "intrinsics"});
  cv::Mat eight_bit = raw;
  if (raw.depth() == CV_16U) {
    raw.convertTo(eight_bit, CV_8U, 1.0 / 257.0);
  } else if (raw.depth() != CV_8U) {
    throw graph::NodeError(file.string() + ": unsupported pixel depth (8- or 16-bit images only)");
  }
  cv::Mat bgr;
  switch (eight_bit.channels()) {
    case 1:
      cv::cvtColor(eight_bit, bgr, cv::COLOR_GRAY2BGR);
      break;
    case 3:
      bgr = eight_bit;
      break;
    case 4:
      cv::cvtColor(eight_bit, bgr, cv::COLOR_BGRA2BGR);
      break;
    default:
      throw graph::NodeError(file.string() + ": unsupported channel count " +
                             std::to_string(eight_bit.channels()));
  }
  return bgr;
}

}  // namespace lintel::io
