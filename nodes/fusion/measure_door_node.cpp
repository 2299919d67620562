// A per-frame, filter-free door measurement from RGB-D (Kalman thesis 2.4; docs/fusion.md,
// "Measurement"): the best-scoring door box -> fusion::measure_door (crop, voxel grid, RANSAC
// plane, outlier removal, the box in the plane with the leaf-edge search) -> one door; the
// best-scoring handle box whose centre lies in the door box -> its handle. What the Kalman
// tracker (fusion.door_tracker) fuses, usable on its own and for tests.
// Departures: no box selection against a tracked door (that is the tracker's, 2.3); world up
// for the box axes is the base's +z (through T_world_base when given). The door's state and
// angle are not measured here (one frame gives no wall to compare with): state closed, angle 0.
// Skipped frames (too few plane inliers, no usable depth) give no door. `width_seen` and
// `height_seen` say whether the box left both side edges (top and bottom) in view; with
// T_world_base the door is in the world frame and says so (`frame_id: world` in the results).
// Inputs:  depth         Depth   registered to `camera` (io.rgbd_source)
//          camera        Camera  known intrinsics and T_base_camera
//          boxes         Boxes   2D detections (door, handle classes)
//          T_world_base  Pose    odometry (optional): doors in the world frame instead of base
// Outputs: doors         Doors   0 or 1 door: centre, normal (towards the camera), width,
//                                height, corners (bottom-left, bottom-right, top-right,
//                                top-left as seen), handle, score = the box's score
// Params:  door_class door, handle_class handle, min_score 0, box_shrink 0, voxel_size_m 0.02,
//          plane_threshold_m 0.015, ransac_iterations 200, min_inlier_fraction 0.5,
//          min_inliers 50, outlier_neighbours 20, outlier_stddev 1, handle_min/max_offset_m
//          0.01/0.12, refine_edges true, edge_step_m 0.01, edge_search 0.15, min/max_depth_m
// Example:
//   - id: measure
//     type: fusion.measure_door
//     params: {voxel_size_m: 0.02, plane_threshold_m: 0.015}
//     inputs: {depth: rgbd.depth, camera: rgbd.camera, boxes: detections.boxes,
//              T_world_base: rgbd.T_world_base}
#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/fusion/door_measurement.hpp"
#include "nodes/fusion/measurement_params.hpp"

namespace lintel::fusion {
namespace {

constexpr graph::Input<Depth> kDepth{"depth", "depth registered to the camera, metres"};
constexpr graph::Input<Camera> kCamera{"camera", "known intrinsics and T_base_camera"};
constexpr graph::Input<Boxes> kBoxes{"boxes", "2D door and handle detections"};
constexpr graph::Input<Pose> kPose{"T_world_base", "odometry: doors in the world frame when given"};
constexpr graph::Output<Doors> kDoors{"doors", "the measured door (0 or 1), base or world frame"};

constexpr const char* kExample = R"(- id: measure
  type: fusion.measure_door
  params: {voxel_size_m: 0.02, plane_threshold_m: 0.015}
  inputs: {depth: rgbd.depth, camera: rgbd.camera, boxes: detections.boxes,
           T_world_base: rgbd.T_world_base}
)";

class MeasureDoorNode final : public graph::Node {
 public:
  explicit MeasureDoorNode(const graph::Params& p)
      : door_class_(p.get_string("door_class")),
        handle_class_(p.get_string("handle_class")),
        min_score_(p.get_double("min_score")),
        params_(read_measurement_params(p)) {}

  void process(graph::ProcessContext& ctx) override {
    const auto depth = ctx.get(kDepth);
    const auto camera = ctx.get(kCamera);
    const auto boxes = ctx.get(kBoxes);
    const auto pose = ctx.get(kPose);
    if (!camera->known)
      throw graph::NodeError("the camera's intrinsics are unknown; fusion.measure_door needs them");
    const Box* door_box = best(*boxes, door_class_, nullptr);
    Doors doors;
    if (door_box != nullptr) {
      const Box* handle_box = best(*boxes, handle_class_, door_box);
      const Eigen::Isometry3d T =
          (pose ? pose->T : Eigen::Isometry3d::Identity()) * camera->T_base_camera;
      MeasurementParams params = params_;
      params.up =
          T.linear().transpose() * Eigen::Vector3d::UnitZ();  // world (or base) up, camera frame
      if (const auto m = measure_door(*depth, *camera, *door_box, handle_box, params)) {
        Door door = to_door(*m, T, door_box->score);
        door.world_frame = pose != nullptr;
        const auto cut = [&](int side) {
          return box_cut(*door_box, side, camera->width, camera->height, params.border_margin);
        };
        door.width_seen = !cut(0) && !cut(1);
        door.height_seen = !cut(2) && !cut(3);
        doors.push_back(std::move(door));
      }
    }
    ctx.emplace(kDoors, std::move(doors));
  }

 private:
  // The best-scoring box of `name` (at least min_score); inside `within` by its centre when given.
  const Box* best(const Boxes& boxes, const std::string& name, const Box* within) const {
    const Box* found = nullptr;
    for (const Box& b : boxes) {
      if (b.class_name != name || b.score < min_score_) continue;
      if (within != nullptr) {
        const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
        if (cx < within->x0 || cx > within->x1 || cy < within->y0 || cy > within->y1) continue;
      }
      if (found == nullptr || b.score > found->score) found = &b;
    }
    return found;
  }

  static Door to_door(const DoorMeasurement& m, const Eigen::Isometry3d& T, double score) {
    Door door;
    door.center = T * m.center;
    door.normal = T.linear() * m.normal;
    door.width = m.width;
    door.height = m.height;
    // DoorMeasurement: TL, TR, BR, BL; Doors: BL, BR, TR, TL as seen.
    door.corners = {T * m.corners[3], T * m.corners[2], T * m.corners[1], T * m.corners[0]};
    door.score = score;
    if (m.handle) {
      Handle handle;
      handle.position = T * *m.handle;
      handle.axis =
          T.linear() * (m.corners[1] - m.corners[0]).normalized();  // along the leaf, horizontal
      handle.cue = "geometry";
      handle.score = m.handle_on_plane ? 0.5 : 1.0;
      door.handle = handle;
    }
    return door;
  }

  std::string door_class_, handle_class_;
  double min_score_;
  MeasurementParams params_;
};

}  // namespace

graph::NodeSpec measure_door_spec() {
  graph::SpecBuilder spec("fusion.measure_door",
                          "Measures the best-scoring door box in one RGB-D frame: plane, size, "
                          "centre, normal and handle (Kalman thesis 2.4), no filtering.");
  spec.input(kDepth)
      .input(kCamera)
      .input(kBoxes)
      .input(kPose, true)
      .output(kDoors)
      .param_string("door_class", "door", "class name of the door boxes")
      .param_string("handle_class", "handle", "class name of the handle boxes")
      .param_double("min_score", 0.0, "", 0, 1, "boxes scoring below this are ignored");
  add_measurement_params(spec);
  return spec.example(kExample).make<MeasureDoorNode>();
}

}  // namespace lintel::fusion
