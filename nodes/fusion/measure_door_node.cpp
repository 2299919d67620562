// A per-frame, filter-free door measurement from RGB-D (Kalman thesis 2.4; docs/fusion.md,
// "Measurement"): the best-scoring door box -> fusion::measure_door (crop, voxel grid, RANSAC
// plane, outlier removal, the box in the plane with the leaf-edge search) -> one door; the
// best-scoring handle box whose centre lies in the door box -> its handle. What the Kalman
// tracker (fusion.door_tracker) fuses, usable on its own and for tests.
// Departures: no box selection against a tracked door (that is the tracker's, 2.3); world up
// for the box axes is the base's +z (through T_world_base when given). The door's state and
// angle are not measured here (one frame gives no wall to compare with): state closed, angle 0.
// Skipped frames (too few plane inliers, no usable depth) give no door.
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
        min_score_(p.get_double("min_score")) {
    params_.box_shrink = p.get_double("box_shrink");
    params_.min_depth = p.get_double("min_depth_m");
    params_.max_depth = p.get_double("max_depth_m");
    params_.voxel_size = p.get_double("voxel_size_m");
    params_.plane_threshold = p.get_double("plane_threshold_m");
    params_.ransac_iterations = static_cast<int>(p.get_int("ransac_iterations"));
    params_.min_inlier_fraction = p.get_double("min_inlier_fraction");
    params_.min_inliers = static_cast<int>(p.get_int("min_inliers"));
    params_.outlier_neighbours = static_cast<int>(p.get_int("outlier_neighbours"));
    params_.outlier_stddev = p.get_double("outlier_stddev");
    params_.handle_min_offset = p.get_double("handle_min_offset_m");
    params_.handle_max_offset = p.get_double("handle_max_offset_m");
    params_.refine_edges = p.get_bool("refine_edges");
    params_.edge_step = p.get_double("edge_step_m");
    params_.edge_search = p.get_double("edge_search");
    if (params_.max_depth <= params_.min_depth)
      throw graph::NodeError("max_depth_m must be larger than min_depth_m");
    if (params_.handle_max_offset <= params_.handle_min_offset)
      throw graph::NodeError("handle_max_offset_m must be larger than handle_min_offset_m");
  }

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
      if (const auto m = measure_door(*depth, *camera, *door_box, handle_box, params))
        doors.push_back(to_door(*m, T, door_box->score));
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
  const MeasurementParams d;
  return graph::SpecBuilder("fusion.measure_door",
                            "Measures the best-scoring door box in one RGB-D frame: plane, size, "
                            "centre, normal and handle (Kalman thesis 2.4), no filtering.")
      .input(kDepth)
      .input(kCamera)
      .input(kBoxes)
      .input(kPose, true)
      .output(kDoors)
      .param_string("door_class", "door", "class name of the door boxes")
      .param_string("handle_class", "handle", "class name of the handle boxes")
      .param_double("min_score", 0.0, "", 0, 1, "boxes scoring below this are ignored")
      .param_double("box_shrink", d.box_shrink, "", 0, 0.4,
                    "fraction of the box trimmed on each side before cropping")
      .param_double("min_depth_m", d.min_depth, "m", 0, 100, "nearer depth returns are ignored")
      .param_double("max_depth_m", d.max_depth, "m", 0, 100, "farther depth returns are ignored")
      .param_double("voxel_size_m", d.voxel_size, "m", 0.001, 1, "voxel grid leaf size (2.4.1)")
      .param_double("plane_threshold_m", d.plane_threshold, "m", 0.001, 0.5,
                    "RANSAC plane inlier distance (2.4.2)")
      .param_int("ransac_iterations", d.ransac_iterations, "", 1, 100000, "RANSAC iterations")
      .param_double("min_inlier_fraction", d.min_inlier_fraction, "", 0, 1,
                    "fewer plane inliers (of the voxels) skip the frame, e.g. a person in front")
      .param_int("min_inliers", d.min_inliers, "", 3, 1000000, "fewer plane inliers skip the frame")
      .param_int("outlier_neighbours", d.outlier_neighbours, "", 1, 1000,
                 "statistical outlier removal: neighbours per point (2.4.3)")
      .param_double("outlier_stddev", d.outlier_stddev, "", 0, 100,
                    "statistical outlier removal: standard deviation multiplier")
      .param_double("handle_min_offset_m", d.handle_min_offset, "m", 0, 1,
                    "handle points stand at least this far in front of the leaf")
      .param_double("handle_max_offset_m", d.handle_max_offset, "m", 0, 1, "and at most this far")
      .param_bool("refine_edges", d.refine_edges,
                  "place the sides on the leaf's depth steps (casing, wall, gap) instead of the "
                  "plane points' extent")
      .param_double("edge_step_m", d.edge_step, "m", 0.001, 0.5,
                    "offset from the leaf plane that ends the leaf")
      .param_double("edge_search", d.edge_search, "", 0.01, 1,
                    "fraction of the box size searched either side of each box side")
      .example(kExample)
      .make<MeasureDoorNode>();
}

}  // namespace lintel::fusion
