// Reads the clouds of a dataset folder (docs/formats.md) with their odometry: frame
// numbers and times from frames.csv, the cloud sensor pose from sensor.yaml, and
// T_world_base from the odometry columns. A frame without a cloud file fails that frame.
// Depth, colour and stereo images come later, with the OpenCV image nodes.
// `repeat` plays the frames that many times (soak tests, bench/bench_soak.cpp): in pass k
// the frame numbers are shifted by k x (last frame number + 1), so they stay unique and
// increasing, and the source names get a "#k" suffix.
// Inputs:  none (source)
// Outputs: cloud          Cloud   CloudXYZ | CloudXYZI | CloudXYZRGB, chosen by point_type
//          T_base_sensor  Pose    cloud sensor pose in the base frame
//          T_world_base   Pose    odometry of the frame (identity when frames.csv has none)
// Params:  path "" (required at run time), point_type xyz, sensor_pose [] (m, deg),
//          repeat 1
// Example:
//   source:
//     id: dataset
//     type: io.dataset_source
//     params: {path: examples/doorway_scan, point_type: xyzi}
#include <algorithm>

#include "graph/node.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/cloud_frames.hpp"
#include "nodes/io/pcd_load.hpp"

namespace lintel::io {
namespace {

constexpr graph::Output<AnyCloud> kCloud{"cloud", "the frame's points in the sensor frame"};
constexpr graph::Output<Pose> kSensorPose{"T_base_sensor", "cloud sensor pose in the base frame"};
constexpr graph::Output<Pose> kOdometry{"T_world_base", "robot pose in the world frame (odometry)"};

constexpr const char* kExample = R"(source:
  id: dataset
  type: io.dataset_source
  params: {path: examples/doorway_scan, point_type: xyzi}
)";

class DatasetSource final : public graph::Source {
 public:
  explicit DatasetSource(const graph::Params& params)
      : reader_(resolve_cloud_input(params.get_string("path"), "cloud",
                                    params.get_list("sensor_pose"), InputKind::DatasetOnly),
                parse_point_type(params.get_string("point_type"))),
        T_base_sensor_(std::make_shared<const Pose>(Pose{reader_.input().T_base_sensor})),
        identity_(std::make_shared<const Pose>()),
        repeat_(params.get_int("repeat")),
        point_type_(parse_point_type(params.get_string("point_type"))) {
    for (const CloudFrame& frame : reader_.input().frames) span_ = std::max(span_, frame.frame + 1);
  }

  std::optional<std::size_t> size() const override {
    return reader_.size() * static_cast<std::size_t>(repeat_);
  }

  bool next(graph::SourceContext& ctx) override {
    const CloudFrame* frame = reader_.next(ctx, kCloud.name);
    if (frame == nullptr && pass_ + 1 < repeat_ && reader_.size() > 0) {
      ++pass_;
      reader_ = CloudFrameReader(reader_.input(), point_type_);
      frame = reader_.next(ctx, kCloud.name);
    }
    if (frame == nullptr) return false;
    if (pass_ > 0) {
      ctx.frame().frame += pass_ * span_;
      std::string& source = ctx.frame().source;
      source += '#';
      source += std::to_string(pass_);
    }
    ctx.set(kSensorPose, T_base_sensor_);
    ctx.set(kOdometry, frame->T_world_base
                           ? std::make_shared<const Pose>(Pose{*frame->T_world_base})
                           : identity_);
    return true;
  }

 private:
  CloudFrameReader reader_;
  std::shared_ptr<const Pose> T_base_sensor_;
  std::shared_ptr<const Pose> identity_;
  std::int64_t repeat_;
  PointType point_type_;
  std::int64_t pass_ = 0;
  std::int64_t span_ = 0;  // last frame number + 1
};

}  // namespace

graph::NodeSpec dataset_source_spec() {
  return graph::SpecBuilder("io.dataset_source",
                            "Reads a dataset folder's clouds with sensor pose and odometry.")
      .output(kCloud, cloud_type_from_point_type_param)
      .output(kSensorPose)
      .output(kOdometry)
      .param_string("path", "",
                    "dataset folder (sensor.yaml + frames.csv, docs/formats.md); the CLI sets it "
                    "from --input")
      .param_enum("point_type", "xyz", kPointTypeChoices,
                  "point type to load; xyzi needs an intensity field, xyzrgb an rgb/rgba field")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "T_base_sensor as [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz Ry Rx); "
                  "overrides sensor.yaml when given")
      .param_int("repeat", 1, "passes", 1, {},
                 "play the dataset this many times, frame numbers continuing (soak tests)")
      .example(kExample)
      .make_source<DatasetSource>();
}

}  // namespace lintel::io
