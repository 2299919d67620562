// The frames of an image input (shared by io.image_source and io.stereo_source): one photo,
// a folder of photos, or a dataset folder's camera sensor(s), resolved once in the source's
// constructor so that configuration errors surface before the graph runs.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/dataset.hpp"

namespace lintel::io {

struct ImageFrame {
  std::vector<std::filesystem::path> files;  // one per requested sensor; empty path = none
  std::string source;                        // relative to the input given (FrameInfo::source)
  std::int64_t frame = 0;
  double t = 0;
  std::optional<Eigen::Isometry3d> T_world_base;
  std::optional<Eigen::Isometry3d> T_base_ee;  // datasets with a sensor on the arm
  std::string missing_reason;                  // why a file is empty
};

struct ImageInput {
  std::vector<ImageFrame> frames;
  std::vector<Camera> cameras;      // one per requested sensor (known = false for bare photos)
  std::vector<SensorInfo> sensors;  // datasets: sensor.yaml's entry per requested sensor
  std::filesystem::path root;       // datasets: the dataset folder
  bool is_dataset = false;
};

// True for the extensions OpenCV reads here: .png .jpg .jpeg .bmp .tif .tiff .pgm .ppm (any case).
bool has_image_extension(const std::filesystem::path& file);

// The camera of a dataset sensor (intrinsics required: datasets always give them).
Camera camera_from_sensor(const SensorInfo& sensor);

// The camera of one frame: `fixed` itself, or for a sensor on the arm (sensor.yaml `mount:
// arm`) a copy with T_base_camera = T_base_ee * T_ee_sensor of that frame. `pinned`: a
// sensor_pose parameter overrides the dataset, arm or not.
std::shared_ptr<const Camera> camera_at(const std::shared_ptr<const Camera>& fixed,
                                        const SensorInfo& sensor, const ImageFrame& frame,
                                        bool pinned);

// Resolves `path`: a dataset folder reads the files of `sensors` (e.g. {"color"} or {"left",
// "right"}); a photo or a folder of photos is allowed only when `sensors` has one entry and
// `allow_photos` is set (photos have no intrinsics: Camera::known = false). Throws
// graph::NodeError naming the path (and frames.csv line) on any problem.
ImageInput resolve_image_input(const std::string& path, const std::vector<std::string>& sensors,
                               bool allow_photos);

// Steps a source through the frames of an ImageInput: fills the FrameInfo, then throws the
// frame's missing_reason when a file is missing (so only that frame fails) and otherwise
// returns it; nullptr at the end.
class ImageFrameReader {
 public:
  explicit ImageFrameReader(const ImageInput& input) : input_(input) {}
  const ImageFrame* next(graph::SourceContext& ctx);
  // The frame's odometry, or the identity when it has none.
  std::shared_ptr<const Pose> odometry(const ImageFrame& frame) const;

 private:
  const ImageInput& input_;
  std::shared_ptr<const Pose> identity_ = std::make_shared<const Pose>();
  std::size_t next_index_ = 0;
};

// How an image file is named in errors: "image" and "intrinsics", or "depth image" and
// "depth intrinsics".
struct ImageKind {
  std::string noun;
  std::string intrinsics;
};

// Reads one image file as it is stored (cv::IMREAD_UNCHANGED). Throws graph::NodeError naming
// the file when it is missing, unreadable or corrupt, and when `expected` is known and the
// size differs from its intrinsics.
cv::Mat read_image_file(const std::filesystem::path& file, const Camera& expected,
                        const ImageKind& kind);

// Reads one image as 8-bit BGR (grey and 16-bit images are converted; alpha dropped).
// Throws graph::NodeError naming the file when it is missing, unreadable or corrupt, and
// when `expected` is known and the size differs from its intrinsics.
cv::Mat read_bgr_image(const std::filesystem::path& file, const Camera& expected);

}  // namespace lintel::io
