// Reads the clouds of a dataset folder (docs/formats.md) with their odometry: frame
// numbers and times from frames.csv, the cloud sensor pose from sensor.yaml, and
// T_world_base from the odometry columns. A frame without a cloud file fails that frame.
// Depth, colour and stereo images come later, with the OpenCV image nodes.
// Inputs:  none (source)
// Outputs: cloud          Cloud   CloudXYZ | CloudXYZI | CloudXYZRGB, chosen by point_type
//          T_base_sensor  Pose    cloud sensor pose in the base frame
//          T_world_base   Pose    odometry of the frame (identity when frames.csv has none)
// Params:  path "" (required at run time), point_type xyz, sensor_pose [] (m, deg)
// Example:
//   source:
//     id: dataset
//     type: io.dataset_source
//     params: {path: examples/doorway_scan, point_type: xyzi}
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
        identity_(std::make_shared<const Pose>()) {}

  std::optional<std::size_t> size() const override { return reader_.size(); }

  bool next(graph::SourceContext& ctx) override {
    const CloudFrame* frame = reader_.next(ctx, kCloud.name);
    if (frame == nullptr) return false;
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
      .example(kExample)
      .make_source<DatasetSource>();
}

}  // namespace lintel::io
