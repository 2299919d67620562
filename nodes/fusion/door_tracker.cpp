// Tracks one target door over an RGB-D sequence with a Kalman filter fused with odometry (Kalman
// thesis, chapter 2, Fig. 2.1). Per frame: predict; re-project the state's corners into the
// image (2.6) as the validation box; select the detection matching it by IoU with the chosen
// strategy (2.3, Algorithm 1; 3.7.2 conservative / bold / aggressive / dummy); measure the door
// in the selected box's depth (2.4, measure_door); move the measurement into the world with the
// odometry; update the filter block-wise (2.5): the normal, then the plane's offset and one
// row per leaf edge in view, so a partial view updates only what it observes (a refinement of
// 3.5.1's suspension of incomplete doors); the handle whenever the leaf's plane is measured and
// the handle box is whole (or, with handle_source network | auto, from the handle network's
// handle on the tracked door); innovation gating refuses outliers. Outputs the target (doors[0])
// in the current base frame with the results extension `track` (docs/formats.md).
// Departures (docs/fusion.md, "Tracker"): the first target is the region of interest
// `initial_roi` or the best-scoring detection (the thesis clicked it in a window); a dimension
// the first view cuts starts from a prior size; the handle is a world point taken at the front
// of its points rather than a door-frame point; the centre's uncertainty turns with the door
// frame; R comes from the axial/lateral noise model scaled to the plane fit; innovation gating
// is added.
// Inputs:  boxes     Boxes   2D door and handle detections (detect.box_file, detect.onnx)
//          depth     Depth   depth registered to the colour camera (metres)
//          camera    Camera  intrinsics and T_base_camera (must be known)
//          odometry  Pose    T_world_base (optional: identity, a robot standing still)
//          handles   Handles handles of detect.handle_heatmap, base frame (optional; read when
//                            handle_source is network or auto)
// Outputs: doors     Doors   the target door (none before the first measurement), base frame
//          boxes     Boxes   the selected `door` (and `handle`) box and the `validation` box
// Params:  strategy conservative, iou_threshold 0.5, initial_roi [] px, initial_sigma 0.1,
//          q_* (process noise per block), gate_chi2 (0 = off), noise model floors, measurement
//          parameters of measure_door, lost_after 30 frames, handle_source boxes (see
//          `lintel nodes`)
// Example:
//   - id: tracker
//     type: fusion.door_tracker
//     params: {strategy: conservative, iou_threshold: 0.5}
//     inputs: {boxes: detect.boxes, depth: input.depth, camera: input.camera,
//              odometry: input.odometry}
#include <cmath>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/fusion/door_tracker_core.hpp"
#include "nodes/fusion/measurement_params.hpp"

namespace lintel::fusion {
namespace {

constexpr graph::Input<Boxes> kBoxesIn{"boxes", "door and handle detections of this frame"};
constexpr graph::Input<Depth> kDepth{"depth", "depth registered to the colour camera, metres"};
constexpr graph::Input<Camera> kCamera{"camera",
                                       "intrinsics and T_base_camera of the colour camera"};
constexpr graph::Input<Pose> kOdometry{"odometry", "T_world_base (odometry); absent: identity"};
constexpr graph::Input<Handles> kHandles{
    "handles",
    "handles of the handle network (detect.handle_heatmap), base frame; see handle_source"};
constexpr graph::Output<Doors> kDoors{"doors", "the target door with `track`, base frame"};
constexpr graph::Output<Boxes> kBoxesOut{"boxes",
                                         "selected door/handle box and the validation box"};

constexpr const char* kExample = R"(- id: tracker
  type: fusion.door_tracker
  params: {strategy: conservative, iou_threshold: 0.5}
  inputs: {boxes: detect.boxes, depth: input.depth, camera: input.camera,
           odometry: input.odometry}
)";

TrackerParams tracker_params(const graph::Params& p) {
  TrackerParams t;
  t.strategy = strategy_from_name(p.get_string("strategy"));
  t.iou_threshold = p.get_double("iou_threshold");
  const std::vector<double>& roi = p.get_list("initial_roi");
  if (!roi.empty()) {
    if (roi.size() != 4 || roi[2] <= roi[0] || roi[3] <= roi[1])
      throw graph::NodeError(
          "initial_roi must be [x0, y0, x1, y1] with x1 > x0 and y1 > y0 (pixels)");
    Box b;
    b.class_name = "roi";
    b.x0 = roi[0];
    b.y0 = roi[1];
    b.x1 = roi[2];
    b.y1 = roi[3];
    t.initial_roi = b;
  }
  t.kalman.initial_sigma = p.get_double("initial_sigma");
  t.kalman.q_centre = p.get_double("q_centre_m");
  t.kalman.q_normal = p.get_double("q_normal");
  t.kalman.q_size = p.get_double("q_size_m");
  t.kalman.q_handle = p.get_double("q_handle_m");
  t.kalman.gate_chi2 = p.get_double("gate_chi2");
  t.noise.max_independent_points = static_cast<int>(p.get_int("max_independent_points"));
  t.noise.centre_floor = p.get_double("centre_floor_m");
  t.noise.size_floor = p.get_double("size_floor_m");
  t.noise.normal_floor = p.get_double("normal_floor");
  t.noise.handle_floor = p.get_double("handle_floor_m");
  t.measurement = read_measurement_params(p);
  // `voxel_m` is the name this parameter had before the measurement parameters were shared
  // with fusion.measure_door; it still works until the next release (docs/fusion.md).
  if (const double old_voxel = p.get_double("voxel_m"); old_voxel > 0)
    t.measurement.voxel_size = old_voxel;
  t.lost_after = static_cast<int>(p.get_int("lost_after"));
  t.handle_needs_complete_door = p.get_bool("handle_needs_complete_door");
  t.prior_width = p.get_double("prior_width_m");
  t.prior_width_sigma = p.get_double("prior_width_sigma_m");
  t.prior_height = p.get_double("prior_height_m");
  t.prior_height_sigma = p.get_double("prior_height_sigma_m");
  t.handle_source = handle_source_from_name(p.get_string("handle_source"));
  t.network_handle_min_offset = p.get_double("network_handle_min_offset_m");
  t.network_handle_max_offset = p.get_double("network_handle_max_offset_m");
  if (t.network_handle_max_offset <= t.network_handle_min_offset)
    throw graph::NodeError("network_handle_max_offset_m (" +
                           std::to_string(t.network_handle_max_offset) +
                           ") must be above network_handle_min_offset_m (" +
                           std::to_string(t.network_handle_min_offset) + ")");
  return t;
}

class DoorTrackerNode final : public graph::Node {
 public:
  explicit DoorTrackerNode(const graph::Params& p)
      : tracker_(tracker_params(p)),
        network_only_(handle_source_from_name(p.get_string("handle_source")) ==
                      HandleSource::Network) {}

  void process(graph::ProcessContext& ctx) override {
    const auto boxes = ctx.get(kBoxesIn);
    const auto depth = ctx.get(kDepth);
    const auto camera = ctx.get(kCamera);
    const auto odometry = ctx.get(kOdometry);
    const auto handles = ctx.get(kHandles);  // null: not connected
    if (network_only_ && !handles)
      throw graph::NodeError(
          "handle_source is network but the `handles` input is not connected: connect "
          "detect.handle_heatmap's handles, or use handle_source auto or boxes");
    if (!camera->known || camera->fx <= 0 || camera->fy <= 0)
      throw graph::NodeError(
          "the camera has no intrinsics; the tracker needs metric depth (feed io.rgbd_source's "
          "camera)");
    if (depth->metres.empty() || depth->metres.cols != camera->width ||
        depth->metres.rows != camera->height || depth->metres.type() != CV_32FC1)
      throw graph::NodeError("depth is " + std::to_string(depth->metres.cols) + "x" +
                             std::to_string(depth->metres.rows) +
                             " (CV_32FC1 expected), the camera " + std::to_string(camera->width) +
                             "x" + std::to_string(camera->height) +
                             ": register the depth to the colour camera");
    const Eigen::Isometry3d T_world_base = odometry ? odometry->T : Eigen::Isometry3d::Identity();
    if (!T_world_base.matrix().allFinite()) throw graph::NodeError("odometry is not finite");
    TrackerFrame frame = tracker_.step(*boxes, *depth, *camera, T_world_base, handles.get());
    Doors doors;
    if (frame.door) doors.push_back(std::move(*frame.door));
    ctx.emplace(kDoors, std::move(doors));
    ctx.emplace(kBoxesOut, std::move(frame.boxes));
  }

 private:
  DoorTracker tracker_;
  bool network_only_;
};

}  // namespace

graph::NodeSpec door_tracker_spec() {
  const TrackerParams d;
  graph::SpecBuilder spec(
      "fusion.door_tracker",
      "Kalman tracking of one target door and its handle from RGB-D detections and odometry.");
  spec.input(kBoxesIn)
      .input(kDepth)
      .input(kCamera)
      .input(kOdometry, /*optional=*/true)
      .input(kHandles, /*optional=*/true)
      .output(kDoors)
      .output(kBoxesOut)
      .param_enum("strategy", "conservative", {"conservative", "bold", "aggressive", "dummy"},
                  "re-projection strategy (thesis 3.7.2)")
      .param_double("iou_threshold", 0.5, "", 0, 1,
                    "IoU with the validation box to accept a detection (Algorithm 1)")
      .param_list("initial_roi", std::vector<double>{}, 0, "px",
                  "[x0, y0, x1, y1] region of the first frames holding the target; [] = "
                  "best-scoring detection")
      .param_double("initial_sigma", d.kalman.initial_sigma, "", 1e-4, 10,
                    "P0 = sigma^2 I (eq. 2.12)")
      .param_double("q_centre_m", d.kalman.q_centre, "m", 0, 1,
                    "process noise of the centre per frame")
      .param_double("q_normal", d.kalman.q_normal, "", 0, 1,
                    "process noise of the normal per frame")
      .param_double("q_size_m", d.kalman.q_size, "m", 0, 1,
                    "process noise of width and height per frame")
      .param_double("q_handle_m", d.kalman.q_handle, "m", 0, 1,
                    "process noise of the handle per frame")
      .param_double(
          "gate_chi2", 30.0, "", 0, 1e6,
          "innovation gate, Mahalanobis^2 per block group (0 = off; 30: p < 1e-4 at 8 dof)")
      .param_int("max_independent_points", d.noise.max_independent_points, "", 1, 1000000,
                 "points of the plane fit counted as independent in R")
      .param_double("centre_floor_m", d.noise.centre_floor, "m", 0, 1,
                    "R floor: in-plane centre sigma")
      .param_double("size_floor_m", d.noise.size_floor, "m", 0, 1, "R floor: width/height sigma")
      .param_double("normal_floor", d.noise.normal_floor, "", 0, 1,
                    "R floor: normal component sigma")
      .param_double("handle_floor_m", d.noise.handle_floor, "m", 0, 1,
                    "R floor: handle sigma per axis")
      .param_double("voxel_m", 0.0, "m", 0, 1,
                    "deprecated name of voxel_size_m (0: not set), removed in the next release")
      .param_int("lost_after", d.lost_after, "frames", 1, 100000,
                 "frames without an update after which the status is `lost`")
      .param_bool("handle_needs_complete_door", d.handle_needs_complete_door,
                  "update the handle only while the whole width of the leaf is in view (thesis "
                  "3.5.1; off by default: the handle is a world point, which needs only the plane)")
      .param_double("prior_width_m", d.prior_width, "m", 0.1, 5,
                    "width a door starts with when the first view does not see both side edges")
      .param_double("prior_width_sigma_m", d.prior_width_sigma, "m", 0.001, 5,
                    "spread of that prior (of the doors the robot meets)")
      .param_double("prior_height_m", d.prior_height, "m", 0.1, 5,
                    "height a door starts with when the first view does not see top and bottom")
      .param_double("prior_height_sigma_m", d.prior_height_sigma, "m", 0.001, 5,
                    "spread of that prior")
      .param_enum("handle_source", "boxes", {"boxes", "network", "auto"},
                  "handle measurement: the handle box's points (boxes), the `handles` input's "
                  "handle on the tracked door (network), or that one when one qualifies, else "
                  "the box's (auto)")
      .param_double("network_handle_min_offset_m", d.network_handle_min_offset, "m", -1, 1,
                    "a network handle must stand at least this far in front of the leaf plane")
      .param_double("network_handle_max_offset_m", d.network_handle_max_offset, "m", -1, 1,
                    "and at most this far (and lie within the leaf's width and height)")
      .serial();
  add_measurement_params(spec);
  return spec.example(kExample).make<DoorTrackerNode>();
}

}  // namespace lintel::fusion
