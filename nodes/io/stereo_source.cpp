// Reads the rectified stereo pairs of a dataset folder (sensors `left` and `right` in
// sensor.yaml and frames.csv) with the rig and odometry. It checks, before anything runs,
// that the pair really is rectified as the stereo nodes assume: the same intrinsics and
// orientation for both cameras, no distortion, and the right camera at +baseline along the
// left camera's x axis (baseline_m, when given, must agree with the poses within 1 mm).
// A missing or corrupt image fails only its frame.
// Inputs:  none (source)
// Outputs: left, right   Image         8-bit BGR
//          stereo        StereoCamera  left camera (intrinsics, T_base_camera) and baseline
//          T_world_base  Pose          odometry of the frame (identity when none)
// Params:  path "" (the CLI fills it from --input), sensor "", sensor_pose [] (m, deg)
// Example:
//   source:
//     id: input
//     type: io.stereo_source
//     params: {path: stereo_dataset/}
#include <cmath>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/image_frames.hpp"

namespace lintel::io {
namespace {

constexpr graph::Output<Image> kLeft{"left", "left image, 8-bit BGR"};
constexpr graph::Output<Image> kRight{"right", "right image, 8-bit BGR"};
constexpr graph::Output<StereoCamera> kStereo{"stereo", "the rectified rig: left camera, baseline"};
constexpr graph::Output<Pose> kOdometry{"T_world_base", "robot pose in the world frame (odometry)"};

constexpr const char* kExample = R"(source:
  id: input
  type: io.stereo_source
  params: {path: stereo_dataset/}
)";

// Throws when the pair is not a rectified rig; returns the baseline (m).
double check_rectified(const Camera& left, const Camera& right, const std::string& where,
                       std::optional<double> stated_baseline) {
  auto fail = [&](const std::string& what) {
    throw graph::NodeError(where + ": left/right are not a rectified stereo pair: " + what +
                           " (rectify the images first; the stereo nodes assume row-aligned "
                           "pinhole images)");
  };
  if (!left.distortion.empty() || !right.distortion.empty()) fail("distortion is given");
  const double tolerance_px = 1e-6;
  if (std::abs(left.fx - right.fx) > tolerance_px || std::abs(left.fy - right.fy) > tolerance_px ||
      std::abs(left.cx - right.cx) > tolerance_px || std::abs(left.cy - right.cy) > tolerance_px ||
      left.width != right.width || left.height != right.height)
    fail("the intrinsics differ");
  const Eigen::Isometry3d T_left_right = left.T_base_camera.inverse() * right.T_base_camera;
  const double angle =
      Eigen::AngleAxisd(T_left_right.rotation()).angle() * 180.0 / 3.14159265358979323846;
  if (angle > 0.1) fail("the cameras are rotated " + std::to_string(angle) + " deg to each other");
  const Eigen::Vector3d offset = T_left_right.translation();
  const double baseline = offset.x();
  if (baseline <= 0 || std::hypot(offset.y(), offset.z()) > 1e-3)
    fail("the right camera is not along the left camera's +x axis");
  if (stated_baseline && std::abs(*stated_baseline - baseline) > 1e-3)
    fail("baseline_m " + std::to_string(*stated_baseline) + " m disagrees with the poses (" +
         std::to_string(baseline) + " m)");
  return stated_baseline.value_or(baseline);
}

class StereoSource final : public graph::Source {
 public:
  explicit StereoSource(const graph::Params& params)
      : input_(resolve_image_input(params.get_string("path"), {"left", "right"}, false)) {
    const std::string where = (input_.root / "sensor.yaml").string();
    if (input_.sensors[0].on_arm || input_.sensors[1].on_arm)
      throw graph::NodeError(where +
                             ": io.stereo_source does not follow a camera on the arm (mount: arm); "
                             "only io.rgbd_source and io.image_source do");
    StereoCamera rig;
    rig.left = input_.cameras[0];
    rig.baseline =
        check_rectified(input_.cameras[0], input_.cameras[1], where, input_.sensors[0].baseline_m);
    const std::vector<double> sensor_pose = params.get_list("sensor_pose");
    if (!sensor_pose.empty()) rig.left.T_base_camera = pose_from_xyz_rpy_deg(sensor_pose);
    stereo_ = std::make_shared<const StereoCamera>(std::move(rig));
  }

  std::optional<std::size_t> size() const override { return input_.frames.size(); }

  bool next(graph::SourceContext& ctx) override {
    const ImageFrame* next = reader_.next(ctx);
    if (next == nullptr) return false;
    const ImageFrame& frame = *next;
    ctx.set(kLeft, std::make_shared<const Image>(
                       Image{read_bgr_image(frame.files[0], input_.cameras[0])}));
    ctx.set(kRight, std::make_shared<const Image>(
                        Image{read_bgr_image(frame.files[1], input_.cameras[1])}));
    ctx.set(kStereo, stereo_);
    ctx.set(kOdometry, reader_.odometry(frame));
    return true;
  }

 private:
  ImageInput input_;
  std::shared_ptr<const StereoCamera> stereo_;
  ImageFrameReader reader_{input_};
};

}  // namespace

graph::NodeSpec stereo_source_spec() {
  return graph::SpecBuilder("io.stereo_source",
                            "Reads a dataset folder's rectified stereo pairs with the rig and "
                            "odometry.")
      .output(kLeft)
      .output(kRight)
      .output(kStereo)
      .output(kOdometry)
      .param_string("path", "",
                    "dataset folder with left and right sensors (docs/formats.md); the CLI "
                    "sets it from --input")
      .param_string("sensor", "",
                    "the robot profile's sensor whose pose is the left camera's (empty: the "
                    "profile's only sensor)")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "left camera pose T_base_camera as [x, y, z, roll_deg, pitch_deg, yaw_deg] "
                  "(R = Rz Ry Rx); overrides sensor.yaml when given")
      .example(kExample)
      .make_source<StereoSource>();
}

}  // namespace lintel::io
