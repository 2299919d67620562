// The ros.* sources (docs/ros.md): frames from a ROS 1 bag, or live from a master (`lintel ros`),
// with the same outputs as the io source each replaces, so every pipeline runs on a bag
// unchanged: `lintel run PIPELINE --input recording.bag` swaps io.dataset_source / io.pcd_source
// for ros.cloud_source, io.rgbd_source for ros.rgbd_source, io.image_source for ros.image_source
// and io.stereo_source for ros.stereo_source, keeping the node id.
// Inputs:  none (sources)
// Outputs: ros.cloud_source   cloud Cloud, T_base_sensor Pose, T_world_base Pose
//          ros.rgbd_source    color Image, depth Depth (registered to the colour camera),
//                             camera Camera, T_world_base Pose
//          ros.image_source   image Image, camera Camera, T_world_base Pose
//          ros.stereo_source  left Image, right Image, stereo StereoCamera, T_world_base Pose
// Params:  path "" (the bag; the CLI fills it from --input), live false (set by `lintel ros`),
//          <sensor>_topic "" (the one topic of the right type), base_frame base_link,
//          world_frame odom, odom_topic "", max_dt_s 0.02, sensor_pose [] (m, deg),
//          point_type xyz (clouds), queue 2 (live)
// Frame numbers count the frames handed out (0, 1, 2, ...); `t` is the primary message's header
// stamp; `source` is "<topic>@<sec>.<nsec>". Frames that cannot be paired are skipped and
// counted; a frame without tf, with an unknown encoding or a corrupt message fails alone, named.
// Example:
//   source:
//     id: rgbd
//     type: ros.rgbd_source
//     params: {path: recordings/approach.bag, base_frame: base_link}
#include <iostream>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/depth_to_color.hpp"
#include "nodes/io/pcd_load.hpp"
#include "ros/frames.hpp"

namespace lintel::ros1 {
namespace {

constexpr graph::Output<AnyCloud> kCloud{"cloud", "the frame's points in the sensor frame"};
constexpr graph::Output<Pose> kSensorPose{"T_base_sensor",
                                          "cloud sensor pose in the base frame (tf)"};
constexpr graph::Output<Pose> kOdometry{"T_world_base",
                                        "robot pose in the world frame (odometry or tf)"};
constexpr graph::Output<Image> kColor{"color", "the frame's colour image, 8-bit BGR"};
constexpr graph::Output<Depth> kDepth{
    "depth", "depth in metres (CV_32FC1, 0 = none) registered to the colour camera"};
constexpr graph::Output<Camera> kCamera{
    "camera", "the colour camera: intrinsics from CameraInfo, T_base_camera from tf"};
constexpr graph::Output<Image> kImage{"image", "the frame's image, 8-bit BGR"};
constexpr graph::Output<Image> kLeft{"left", "left image, 8-bit BGR"};
constexpr graph::Output<Image> kRight{"right", "right image, 8-bit BGR"};
constexpr graph::Output<StereoCamera> kStereo{"stereo", "the rectified rig: left camera, baseline"};

Topics topics_from(const graph::Params& p) {
  Topics t;
  const auto get = [&p](const char* name, std::string& into) {
    if (p.has(name)) into = p.get_string(name);
  };
  get("cloud_topic", t.cloud);
  get("color_topic", t.color);
  get("color_info_topic", t.color_info);
  get("depth_topic", t.depth);
  get("depth_info_topic", t.depth_info);
  get("left_topic", t.left);
  get("left_info_topic", t.left_info);
  get("right_topic", t.right);
  get("right_info_topic", t.right_info);
  get("odom_topic", t.odom);
  get("base_frame", t.base_frame);
  get("world_frame", t.world_frame);
  t.max_dt_s = p.get_double("max_dt_s");
  if (p.get_bool("live")) {  // a master has no "the one topic": live nodes default to these
    const Topics d = default_topics();
    for (auto [mine, fallback] : {std::pair{&t.cloud, &d.cloud},
                                  {&t.color, &d.color},
                                  {&t.depth, &d.depth},
                                  {&t.left, &d.left},
                                  {&t.right, &d.right}})
      if (mine->empty()) *mine = *fallback;
  }
  return t;
}

// The frames of the bag `path`, or of the live subscription.
class RosSource : public graph::Source {
 public:
  RosSource(const graph::Params& p, Family family, const std::string& point_type) {
    const std::vector<double> pose = p.get_list("sensor_pose");
    if (!pose.empty()) sensor_pose_ = pose_from_xyz_rpy_deg(pose);
    try {
      if (p.get_bool("live")) {
        LiveOptions options;
        options.queue = static_cast<std::size_t>(p.get_int("queue"));
        stream_ = open_live(family, topics_from(p), point_type, options);
      } else {
        const std::string& path = p.get_string("path");
        if (path.empty())
          throw graph::NodeError("no bag given: set path (the CLI sets it from --input)");
        stream_ = std::make_unique<BagFrames>(path, family, topics_from(p), point_type);
      }
    } catch (const RosError& e) {
      throw graph::NodeError(e.what());
    }
  }

  std::optional<std::size_t> size() const override { return stream_->size(); }

  bool next(graph::SourceContext& ctx) override {
    std::optional<RosFrame> frame = stream_->next();
    if (!frame) {
      std::cerr << "lintel: " << stream_->stats().summary() << "\n";
      return false;
    }
    ctx.frame().frame = frame->index;
    ctx.frame().t = frame->t;
    ctx.frame().source = frame->source;
    if (!frame->error.empty()) throw graph::NodeError(frame->source + ": " + frame->error);
    emit(*frame, ctx);
    ctx.set(kOdometry, std::make_shared<const Pose>(
                           Pose{frame->T_world_base.value_or(Eigen::Isometry3d::Identity())}));
    return true;
  }

 protected:
  virtual void emit(RosFrame& frame, graph::SourceContext& ctx) = 0;

  // The camera as the frame gives it, with sensor_pose in place of tf's when set.
  Camera posed(Camera camera) const {
    if (sensor_pose_) camera.T_base_camera = *sensor_pose_;
    return camera;
  }

  std::optional<Eigen::Isometry3d> sensor_pose_;

 private:
  std::unique_ptr<FrameStream> stream_;
};

class CloudSource final : public RosSource {
 public:
  explicit CloudSource(const graph::Params& p)
      : RosSource(p, Family::Cloud, p.get_string("point_type")) {}

 private:
  void emit(RosFrame& frame, graph::SourceContext& ctx) override {
    ctx.set_packet(kCloud.name, frame.cloud);
    ctx.set(kSensorPose,
            std::make_shared<const Pose>(Pose{sensor_pose_.value_or(frame.T_base_sensor)}));
  }
};

class RgbdSource final : public RosSource {
 public:
  explicit RgbdSource(const graph::Params& p) : RosSource(p, Family::Rgbd, "") {}

 private:
  void emit(RosFrame& frame, graph::SourceContext& ctx) override {
    for (const Camera* c : {&frame.color_camera, &frame.depth_camera})
      for (const double d : c->distortion)
        if (d != 0.0)
          throw graph::NodeError(
              frame.source +
              ": the CameraInfo gives lens distortion; ros.rgbd_source reads undistorted "
              "(rectified) RGB-D images only");
    // The registration is rebuilt only when a camera changes (CameraInfo or tf).
    if (!to_color_ || !io::same_camera(to_color_->depth_camera(), frame.depth_camera) ||
        !io::same_camera(to_color_->color_camera(), frame.color_camera) ||
        scale_ != frame.depth_scale) {
      to_color_.emplace(frame.depth_camera, frame.color_camera, frame.depth_scale);
      scale_ = frame.depth_scale;
    }
    cv::Mat metres = (*to_color_)(frame.depth);
    ctx.set(kColor, std::make_shared<const Image>(Image{std::move(frame.color)}));
    ctx.set(kDepth, std::make_shared<const Depth>(Depth{std::move(metres)}));
    ctx.set(kCamera, std::make_shared<const Camera>(posed(frame.color_camera)));
  }

  std::optional<io::DepthToColor> to_color_;
  double scale_ = 0;
};

class ImageSource final : public RosSource {
 public:
  explicit ImageSource(const graph::Params& p) : RosSource(p, Family::Image, "") {}

 private:
  void emit(RosFrame& frame, graph::SourceContext& ctx) override {
    ctx.set(kImage, std::make_shared<const Image>(Image{std::move(frame.color)}));
    ctx.set(kCamera, std::make_shared<const Camera>(posed(frame.color_camera)));
  }
};

class StereoSource final : public RosSource {
 public:
  explicit StereoSource(const graph::Params& p) : RosSource(p, Family::Stereo, "") {}

 private:
  void emit(RosFrame& frame, graph::SourceContext& ctx) override {
    StereoCamera rig{posed(frame.left_camera), frame.baseline_m};
    rig.left.distortion.clear();  // rectified: P, not K and D
    ctx.set(kLeft, std::make_shared<const Image>(Image{std::move(frame.left)}));
    ctx.set(kRight, std::make_shared<const Image>(Image{std::move(frame.right)}));
    ctx.set(kStereo, std::make_shared<const StereoCamera>(std::move(rig)));
  }
};

// The parameters every ros.* source takes; `topics` lists the topic parameters of its family.
graph::SpecBuilder common(graph::SpecBuilder builder, const std::vector<std::string>& topics) {
  builder
      .param_string("path", "", "the ROS 1 bag to read (docs/ros.md); the CLI sets it from --input")
      .param_bool("live", false,
                  "subscribe to a running master instead of reading a bag (`lintel ros` sets it)");
  for (const std::string& topic : topics)
    builder.param_string(topic, "",
                         "topic to read; empty: the one topic of the right type in the bag (live: "
                         "the name in docs/ros.md); CameraInfo: the image topic's camera_info");
  builder
      .param_string("odom_topic", "",
                    "nav_msgs/Odometry topic for T_world_base; empty: the one in the bag, "
                    "else tf world_frame <- base_frame; 'none': no odometry")
      .param_string("base_frame", "base_link", "tf frame of the robot base (lintel's base frame)")
      .param_string("world_frame", "odom",
                    "tf frame of odometry, used when there is no Odometry topic; empty: none")
      .param_double("max_dt_s", 0.02, "s", 0.0, 10.0,
                    "largest stamp difference between paired topics and with odometry")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "T_base_sensor as [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz Ry Rx); "
                  "overrides tf when given")
      .param_int("queue", 2, "frames", 1, 100,
                 "live: frames waiting for the graph; older ones are dropped (and counted) when "
                 "input outpaces the graph");
  return builder;
}

}  // namespace

graph::NodeSpec cloud_source_spec() {
  return common(graph::SpecBuilder("ros.cloud_source",
                                   "Reads PointCloud2 frames from a ROS 1 bag or a live topic, "
                                   "with the sensor pose and odometry from tf."),
                {"cloud_topic"})
      .output(kCloud, io::cloud_type_from_point_type_param)
      .output(kSensorPose)
      .output(kOdometry)
      .param_enum("point_type", "xyz", io::kPointTypeChoices,
                  "point type to read; xyzi needs an intensity field, xyzrgb an rgb/rgba field")
      .example("source:\n  id: scan\n  type: ros.cloud_source\n  params: {path: scan.bag}\n")
      .make_source<CloudSource>();
}

graph::NodeSpec rgbd_source_spec() {
  return common(graph::SpecBuilder("ros.rgbd_source",
                                   "Reads colour + depth Image and CameraInfo topics from a ROS 1 "
                                   "bag or live, the depth registered to the colour camera."),
                {"color_topic", "color_info_topic", "depth_topic", "depth_info_topic"})
      .output(kColor)
      .output(kDepth)
      .output(kCamera)
      .output(kOdometry)
      .example("source:\n  id: rgbd\n  type: ros.rgbd_source\n  params: {path: approach.bag}\n")
      .make_source<RgbdSource>();
}

graph::NodeSpec image_source_spec() {
  return common(graph::SpecBuilder("ros.image_source",
                                   "Reads an Image topic (and its CameraInfo when there is one) "
                                   "from a ROS 1 bag or live."),
                {"color_topic", "color_info_topic"})
      .output(kImage)
      .output(kCamera)
      .output(kOdometry)
      .example("source:\n  id: input\n  type: ros.image_source\n  params: {path: photos.bag}\n")
      .make_source<ImageSource>();
}

graph::NodeSpec stereo_source_spec() {
  return common(graph::SpecBuilder("ros.stereo_source",
                                   "Reads a rectified stereo pair (Image + CameraInfo, baseline "
                                   "from the right P) from a ROS 1 bag or live."),
                {"left_topic", "left_info_topic", "right_topic", "right_info_topic"})
      .output(kLeft)
      .output(kRight)
      .output(kStereo)
      .output(kOdometry)
      .example("source:\n  id: input\n  type: ros.stereo_source\n  params: {path: stereo.bag}\n")
      .make_source<StereoSource>();
}

}  // namespace lintel::ros1
