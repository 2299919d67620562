// Reads point clouds from a .pcd file, a folder of .pcd files, or a dataset folder.
// A folder is read in file-name order (other files are ignored); a dataset folder
// (docs/formats.md) gives frame numbers, times and the sensor pose. Each frame's
// FrameInfo.source is its file relative to the input given. Organised clouds keep
// width x height and their NaN points.
// Inputs:  none (source)
// Outputs: cloud          Cloud   CloudXYZ | CloudXYZI | CloudXYZRGB, chosen by point_type
//          T_base_sensor  Pose    sensor pose in the base frame: sensor_pose, else the dataset's,
//                                 else a bare PCD's VIEWPOINT (its points are moved into that
//                                 sensor frame), else identity
// Params:  path "" (required at run time; the CLI fills it from --input), point_type xyz,
//          sensor "" (robot-profile sensor whose pose is used), sensor_pose [] (m, deg)
// Example:
//   source:
//     id: scan
//     type: io.pcd_source
//     params: {path: examples/doorway_scan, point_type: xyzi}
#include "graph/node.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/cloud_frames.hpp"
#include "nodes/io/pcd_load.hpp"

namespace lintel::io {
namespace {

constexpr graph::Output<AnyCloud> kCloud{"cloud", "the frame's points in the sensor frame"};
constexpr graph::Output<Pose> kSensorPose{"T_base_sensor", "sensor pose in the base frame"};

constexpr const char* kExample = R"(source:
  id: scan
  type: io.pcd_source
  params: {path: examples/doorway_scan, point_type: xyzi}
)";

class PcdSource final : public graph::Source {
 public:
  explicit PcdSource(const graph::Params& params)
      // `sensor` only selects the robot profile's pose (the loader turns it into
      // sensor_pose); a dataset always provides its clouds as the `cloud` sensor.
      : reader_(resolve_cloud_input(params.get_string("path"), "", params.get_list("sensor_pose"),
                                    InputKind::AnyCloudInput),
                parse_point_type(params.get_string("point_type"))) {}

  std::optional<std::size_t> size() const override { return reader_.size(); }

  bool next(graph::SourceContext& ctx) override {
    if (reader_.next(ctx, kCloud.name) == nullptr) return false;
    if (!T_base_sensor_ || T_base_sensor_->T.matrix() != reader_.T_base_sensor().matrix())
      T_base_sensor_ = std::make_shared<const Pose>(Pose{reader_.T_base_sensor()});
    ctx.set(kSensorPose, T_base_sensor_);
    return true;
  }

 private:
  CloudFrameReader reader_;
  std::shared_ptr<const Pose> T_base_sensor_;  // shared while it stays the same
};

}  // namespace

graph::NodeSpec pcd_source_spec() {
  return graph::SpecBuilder("io.pcd_source",
                            "Reads clouds from a .pcd file, a folder of .pcd files or a dataset "
                            "folder.")
      .output(kCloud, cloud_type_from_point_type_param)
      .output(kSensorPose)
      .param_string("path", "",
                    "a .pcd file, a folder of .pcd files (read in file-name order) or a dataset "
                    "folder with frames.csv; the CLI sets it from --input")
      .param_enum("point_type", "xyz", kPointTypeChoices,
                  "point type to load; xyzi needs an intensity field, xyzrgb an rgb/rgba field")
      .param_string("sensor", "",
                    "name of the robot-profile sensor (pipelines/robots/*.yaml) whose pose "
                    "becomes sensor_pose; empty: the profile's only sensor")
      .param_list("sensor_pose", std::vector<double>{}, 0, "m, deg",
                  "T_base_sensor as [x, y, z, roll_deg, pitch_deg, yaw_deg] (R = Rz Ry Rx); "
                  "overrides sensor.yaml; empty: from the dataset, else each bare PCD's "
                  "VIEWPOINT (points stored in the base frame), else identity")
      .example(kExample)
      .make_source<PcdSource>();
}

}  // namespace lintel::io
