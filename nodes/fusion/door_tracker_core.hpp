// The per-frame logic of fusion.door_tracker (Kalman thesis, Fig. 2.1), without the graph:
// predict -> validation box from the state (2.6) -> box selection (2.3, 3.7.2) -> door
// measurement (2.4, measure_door) -> camera to world by odometry -> block-wise Kalman update
// with the suspension rules of 3.5.1 (2.5) -> the target door in the current base frame.
// Used by the node (door_tracker.cpp) and by the tests and benchmarks directly.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/fusion/box_selector.hpp"
#include "nodes/fusion/door_measurement.hpp"
#include "nodes/fusion/kalman.hpp"

namespace lintel::fusion {

// Where the handle measurement of a frame comes from (docs/fusion.md, "Handles from the heat-map
// network"): the handle box's points in front of the leaf (boxes, the thesis's 2.4), the handle
// network's handle on the tracked door (network), or that one when one qualifies and else the
// box's (auto).
enum class HandleSource { Boxes, Network, Auto };
HandleSource handle_source_from_name(const std::string& name);  // throws on an unknown name

struct TrackerParams {
  Strategy strategy = Strategy::Conservative;
  double iou_threshold = 0.5;
  std::optional<Box> initial_roi;  // pixels of the first frame; none: best-scoring detection
  KalmanParams kalman;
  NoiseModelParams noise;
  MeasurementParams measurement;
  double near_m = 0.05;    // near plane of the re-projection
  double margin_px = 2.0;  // corners this close to the border count as leaving the image
  int lost_after = 30;     // frames without an update after which the target is "lost"
  // Thesis 3.5.1 updates the handle only while the whole door is in view, because its handle
  // is stored relative to the door centre; ours is a world point (kalman.hpp), so the default
  // lets a handle through whenever the leaf's plane is measured (a camera at the handle).
  bool handle_needs_complete_door = false;
  // A door the first view does not see whole starts with these sizes along the dimensions it
  // cut (sigma: the spread of real doors), its centre placed from the edge that is in view.
  double prior_width = 0.9, prior_width_sigma = 0.15;    // m (0.7-1.1 m leaves)
  double prior_height = 2.03, prior_height_sigma = 0.1;  // m (1.98-2.13 m leaves)
  double hinge_min_offset = 0.1;  // m of handle offset from the centre line to call the hinge side
  HandleSource handle_source = HandleSource::Boxes;
  // A network handle is on the tracked door when it stands this far in front of the frame's
  // measured leaf plane (the plane the box-based handle points are taken against) and lies
  // within the leaf's extent in the filter's door frame.
  double network_handle_min_offset = 0.0, network_handle_max_offset = 0.15;  // m
  std::string door_class = "door", handle_class = "handle";
};

struct TrackerFrame {
  std::optional<Door> door;  // the target in the current base frame, with `track`; none before init
  Boxes boxes;               // selected door (and handle) box, and the validation box
  std::string note;          // why nothing was measured this frame, when nothing was
};

class DoorTracker {
 public:
  explicit DoorTracker(TrackerParams params);

  // One frame. `camera` must be known and `depth` its size (the node checks both).
  // `network_handles`: this frame's handles from the handle network (base frame), or null
  // (none connected); read only when handle_source is network or auto.
  TrackerFrame step(const Boxes& detections, const Depth& depth, const Camera& camera,
                    const Eigen::Isometry3d& T_world_base,
                    const Handles* network_handles = nullptr);

  const DoorKalman& filter() const { return filter_; }
  int measurements() const { return measurements_; }

 private:
  std::array<Eigen::Vector3d, 4> corners_world()
      const;  // gt order: hinge-bottom, latch-bottom, ...
  void initialise(const DoorMeasurement& m, const Eigen::Isometry3d& T_world_camera,
                  const MeasurementSigmas& sig, const bool side_cut[4]);
  // Block-wise update from one measurement; fills updated / gated.
  void update_door(const DoorMeasurement& m, const Eigen::Isometry3d& T_world_camera,
                   const MeasurementSigmas& sig, const bool side_cut[4],
                   std::vector<Block>& updated, std::vector<Block>& gated);
  // The highest-scoring network handle (world) on the tracked door, after the door update.
  std::optional<Eigen::Vector3d> network_handle(const Handles& handles, const DoorMeasurement& m,
                                                const Eigen::Isometry3d& T_world_base,
                                                const Eigen::Isometry3d& T_world_camera) const;
  std::string hinge() const;
  Door door_in_base(const Eigen::Isometry3d& T_base_world) const;

  TrackerParams params_;
  DoorKalman filter_;
  int measurements_ = 0;
  int frames_since_update_ = 0;
  double last_score_ = 0;
  bool handle_from_network_ = false;  // the last handle update used a network handle
  Eigen::Vector3d reference_normal_ = Eigen::Vector3d::UnitX();
};

}  // namespace lintel::fusion
