// Reads a dataset folder's RGB-D frames (docs/formats.md, "Dataset folder"; docs/fusion.md,
// "RGB-D input"): the colour image, the depth image registered to the colour camera, the
// colour camera and the odometry. Depth PNGs are uint16, metres = value * depth_scale.
// Registration (Kalman thesis 2.4: "the depth image has to be perfectly synchronized and
// aligned with the RGB image"): when the depth and colour sensors share intrinsics and pose
// the depth passes through; when they share only the pose (a phone's LiDAR depth at 256x192
// beside its 1920x1440 colour) each colour pixel takes the depth of the depth pixel its ray
// falls in (nearest neighbour: no depth is interpolated across an edge); otherwise every
// depth pixel is moved into the colour camera (back-project, T_color_depth, project to the
// nearest pixel) with a z-buffer, the nearest return winning, and colour pixels no depth
// pixel lands on stay 0 (no hole filling).
// Datasets with lens distortion are refused (the sensors must be undistorted). A missing,
// corrupt or mis-sized file fails only its frame, naming the file.
// Inputs:  none (source)
// Outputs: color         Image   8-bit BGR
//          depth         Depth   CV_32FC1 metres registered to the colour camera, 0 = none
//          camera        Camera  the colour sensor: intrinsics, T_base_camera, known = true
//          T_world_base  Pose    odometry of the frame (identity when none)
// Params:  path "" (the CLI fills it from --input), sensor_pose [] (m, deg)
// Example:
//   source:
//     id: rgbd
//     type: io.rgbd_source
//     params: {path: recordings/approach/}
#include <opencv2/imgcodecs.hpp>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/depth_to_color.hpp"
#include "nodes/io/image_frames.hpp"

namespace lintel::io {
namespace {

constexpr graph::Output<Image> kColor{"color", "the frame's colour image, 8-bit BGR"};
constexpr graph::Output<Depth> kDepth{
    "depth", "depth in metres (CV_32FC1, 0 = none) registered to the colour camera"};
constexpr graph::Output<Camera> kCamera{"camera",
                                        "the colour camera: intrinsics and T_base_camera"};
constexpr graph::Output<Pose> kOdometry{"T_world_base", "robot pose in the world frame (odometry)"};

constexpr const char* kExample = R"(source:
  id: rgbd
  type: io.rgbd_source
  params: {path: recordings/approach/}
)";

constexpr std::size_t kColorIndex = 0, kDepthIndex = 1;

void check_camera(const SensorInfo& sensor, const std::filesystem::path& yaml) {
  const CameraIntrinsics& k = *sensor.intrinsics;  // the dataset reader requires them
  if (!(k.fx > 0) || !(k.fy > 0) || k.width <= 0 || k.height <= 0)
    throw graph::NodeError(yaml.string() + ": sensor '" + sensor.name +
                           "' needs fx, fy > 0 and a positive image size");
  for (const double c : sensor.distortion)
    if (c != 0.0)
      throw graph::NodeError(
          yaml.string() + ": sensor '" + sensor.name +
          "' has lens distortion; io.rgbd_source reads undistorted RGB-D data only");
}

class RgbdSource final : public graph::Source {
 public:
  explicit RgbdSource(const graph::Params& params)
      : input_(resolve_image_input(params.get_string("path"), {"color", "depth"}, false)) {
    const std::filesystem::path yaml = input_.root / "sensor.yaml";
    check_camera(input_.sensors[kColorIndex], yaml);
    check_camera(input_.sensors[kDepthIndex], yaml);
    const std::optional<double> scale = input_.sensors[kDepthIndex].depth_scale;
    if (!scale || !(*scale > 0))
      throw graph::NodeError(yaml.string() + ": sensor 'depth' needs depth_scale > 0 (m per unit)");
    depth_scale_ = *scale;
    color_ = input_.cameras[kColorIndex];
    depth_camera_ = input_.cameras[kDepthIndex];
    if (input_.sensors[kColorIndex].on_arm != input_.sensors[kDepthIndex].on_arm)
      throw graph::NodeError(yaml.string() +
                             ": sensors 'color' and 'depth' must both be on the arm (mount: arm) "
                             "or both on the base; the depth is registered with their fixed "
                             "relative pose");
    to_color_.emplace(depth_camera_, color_, depth_scale_);
    Camera emitted = color_;
    const std::vector<double> sensor_pose = params.get_list("sensor_pose");
    pinned_ = !sensor_pose.empty();
    if (pinned_) emitted.T_base_camera = pose_from_xyz_rpy_deg(sensor_pose);
    camera_ = std::make_shared<const Camera>(std::move(emitted));
  }

  std::optional<std::size_t> size() const override { return input_.frames.size(); }

  bool next(graph::SourceContext& ctx) override {
    const ImageFrame* next = reader_.next(ctx);
    if (next == nullptr) return false;
    const ImageFrame& frame = *next;
    cv::Mat bgr = read_bgr_image(frame.files[kColorIndex], color_);
    const cv::Mat raw = read_depth(frame.files[kDepthIndex]);
    cv::Mat metres = (*to_color_)(raw);
    ctx.set(kColor, std::make_shared<const Image>(Image{std::move(bgr)}));
    ctx.set(kDepth, std::make_shared<const Depth>(Depth{std::move(metres)}));
    ctx.set(kCamera, camera_at(camera_, input_.sensors[kColorIndex], frame, pinned_));
    ctx.set(kOdometry, reader_.odometry(frame));
    return true;
  }

 private:
  cv::Mat read_depth(const std::filesystem::path& file) const {
    cv::Mat raw = read_image_file(file, depth_camera_, {"depth image", "depth intrinsics"});
    if (raw.type() != CV_16UC1)
      throw graph::NodeError(file.string() + ": depth images must be single-channel uint16 PNGs");
    return raw;
  }

  ImageInput input_;
  double depth_scale_ = 0.001;
  Camera color_, depth_camera_;
  std::optional<DepthToColor> to_color_;
  std::shared_ptr<const Camera> camera_;
  bool pinned_ = false;  // sensor_pose given: it overrides the dataset's pose, arm or not
  ImageFrameReader reader_{input_};
};

}  // namespace

graph::NodeSpec rgbd_source_spec() {
  return graph::SpecBuilder(
             "io.rgbd_source",
             "Reads a dataset folder's colour and depth frames, the depth registered "
             "to the colour camera, with the colour camera and odometry.")
      .output(kColor)
      .output(kDepth)
      .output(kCamera)
      .output(kOdometry)
      .param_string("path", "",
                    "a dataset folder with color and depth sensors (docs/formats.md); the CLI sets "
                    "it from --input")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "T_base_camera of the colour camera as [x, y, z, roll_deg, pitch_deg, yaw_deg] "
                  "(R = Rz Ry Rx); overrides sensor.yaml when given")
      .example(kExample)
      .make_source<RgbdSource>();
}

}  // namespace lintel::io
