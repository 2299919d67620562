// Reads images: one photo, a folder of photos (JPEG, PNG, ... of any size, in file-name order),
// or a dataset folder's camera (`sensor`, default color) with its intrinsics and odometry.
// Each frame's FrameInfo.source names its file relative to the input, so results of a photo
// folder can be matched back to the photos. A corrupt or missing file fails only its frame.
// Dataset images with distortion in sensor.yaml are undistorted (`undistort`, default on), so
// the emitted Camera has no distortion left and pinhole geometry holds downstream.
// Inputs:  none (source)
// Outputs: image         Image   8-bit BGR (grey and 16-bit files are converted)
//          camera        Camera  intrinsics and T_base_camera; known = false for photos
//                                without `intrinsics`
//          T_world_base  Pose    odometry of the frame (identity when none)
// Params:  path "" (the CLI fills it from --input), sensor color, undistort true,
//          intrinsics [] ([fx, fy, cx, cy] for photos), sensor_pose [] (m, deg)
// Example:
//   source:
//     id: input
//     type: io.image_source
//     params: {path: photos/}
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/image_frames.hpp"

namespace lintel::io {
namespace {

constexpr graph::Output<Image> kImage{"image", "the frame's image, 8-bit BGR"};
constexpr graph::Output<Camera> kCamera{"camera",
                                        "intrinsics and pose of the camera (known = false for "
                                        "photos without intrinsics)"};
constexpr graph::Output<Pose> kOdometry{"T_world_base", "robot pose in the world frame (odometry)"};

constexpr const char* kExample = R"(source:
  id: input
  type: io.image_source
  params: {path: photos/}
)";

class ImageSource final : public graph::Source {
 public:
  explicit ImageSource(const graph::Params& params)
      : input_(resolve_image_input(params.get_string("path"), {dataset_sensor(params)}, true)),
        undistort_(params.get_bool("undistort")) {
    Camera& camera = input_.cameras.front();
    const std::vector<double> intrinsics = params.get_list("intrinsics");
    if (!intrinsics.empty()) {
      if (intrinsics.size() != 4 || intrinsics[0] <= 0 || intrinsics[1] <= 0)
        throw graph::NodeError("intrinsics must be [fx, fy, cx, cy] with fx, fy > 0 (px)");
      camera.fx = intrinsics[0];
      camera.fy = intrinsics[1];
      camera.cx = intrinsics[2];
      camera.cy = intrinsics[3];
      if (!input_.is_dataset) camera.width = camera.height = 0;  // taken from each photo
      camera.known = true;
      photo_intrinsics_ = !input_.is_dataset;
      if (input_.is_dataset) camera.distortion.clear();
    }
    const std::vector<double> sensor_pose = params.get_list("sensor_pose");
    pinned_ = !sensor_pose.empty();
    if (pinned_) camera.T_base_camera = pose_from_xyz_rpy_deg(sensor_pose);
    if (camera.known && !camera.distortion.empty() && undistort_) prepare_undistortion(camera);
    if (camera.known && !photo_intrinsics_) camera_ = std::make_shared<const Camera>(camera);
  }

  std::optional<std::size_t> size() const override { return input_.frames.size(); }

  bool next(graph::SourceContext& ctx) override {
    const ImageFrame* next = reader_.next(ctx);
    if (next == nullptr) return false;
    const ImageFrame& frame = *next;

    const Camera& camera = input_.cameras.front();
    cv::Mat bgr = read_bgr_image(frame.files.front(), photo_intrinsics_ ? Camera{} : camera);
    if (!map_x_.empty()) {
      cv::Mat rectified;
      cv::remap(bgr, rectified, map_x_, map_y_, cv::INTER_LINEAR);
      bgr = rectified;
    }
    std::shared_ptr<const Camera> frame_camera =
        camera_ && input_.is_dataset ? camera_at(camera_, input_.sensors.front(), frame, pinned_)
                                     : camera_;
    if (!frame_camera) {
      Camera per_photo = camera;
      per_photo.width = bgr.cols;
      per_photo.height = bgr.rows;
      frame_camera = std::make_shared<const Camera>(std::move(per_photo));
    }
    ctx.set(kImage, std::make_shared<const Image>(Image{bgr}));
    ctx.set(kCamera, frame_camera);
    ctx.set(kOdometry, reader_.odometry(frame));
    return true;
  }

 private:
  static std::string dataset_sensor(const graph::Params& params) {
    const std::string sensor = params.get_string("sensor");
    return sensor.empty() ? "color" : sensor;
  }

  // Undistortion maps computed once; the emitted camera then has no distortion.
  void prepare_undistortion(Camera& camera) {
    const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
    cv::initUndistortRectifyMap(K, camera.distortion, cv::noArray(), K,
                                cv::Size(camera.width, camera.height), CV_32FC1, map_x_, map_y_);
    camera.distortion.clear();
  }

  ImageInput input_;
  bool undistort_ = true;
  bool photo_intrinsics_ = false;
  std::shared_ptr<const Camera> camera_;  // the same every frame (datasets), but see camera_at
  bool pinned_ = false;                   // sensor_pose given: it overrides the dataset's pose
  cv::Mat map_x_, map_y_;
  ImageFrameReader reader_{input_};
};

}  // namespace

graph::NodeSpec image_source_spec() {
  return graph::SpecBuilder("io.image_source",
                            "Reads a photo, a folder of photos, or a dataset folder's camera "
                            "images with intrinsics and odometry.")
      .output(kImage)
      .output(kCamera)
      .output(kOdometry)
      .param_string("path", "",
                    "a photo, a folder of photos (JPEG/PNG, file-name order) or a dataset folder "
                    "(docs/formats.md); the CLI sets it from --input")
      .param_string("sensor", "",
                    "dataset camera to read (color, left, right; empty = color); also the robot "
                    "profile's sensor whose pose is used")
      .param_bool("undistort", true,
                  "undistort dataset images whose sensor.yaml gives distortion, so downstream "
                  "nodes see a pinhole camera")
      .param_list("intrinsics", std::vector<double>{}, 0, "px",
                  "[fx, fy, cx, cy] for photos (or to override a dataset's); empty = from "
                  "sensor.yaml, unknown for photos")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "T_base_camera as [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz Ry Rx); "
                  "overrides sensor.yaml when given")
      .example(kExample)
      .make_source<ImageSource>();
}

}  // namespace lintel::io
