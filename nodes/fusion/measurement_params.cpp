#include "nodes/fusion/measurement_params.hpp"

namespace lintel::fusion {

void add_measurement_params(graph::SpecBuilder& spec) {
  const MeasurementParams d;
  spec.param_double("box_shrink", d.box_shrink, "", 0, 0.4,
                    "fraction of the box trimmed on each side before cropping")
      .param_double("min_depth_m", d.min_depth, "m", 0, 100, "nearer depth returns are ignored")
      .param_double("max_depth_m", d.max_depth, "m", 0, 100, "farther depth returns are ignored")
      .param_double("voxel_size_m", d.voxel_size, "m", 0.001, 1, "voxel grid leaf size (2.4.1)")
      .param_double("plane_threshold_m", d.plane_threshold, "m", 0.001, 0.5,
                    "RANSAC plane inlier distance (2.4.2)")
      .param_int("ransac_iterations", d.ransac_iterations, "", 1, 100000, "RANSAC iterations")
      .param_int("ransac_sample", d.ransac_sample, "", 0, 10000000,
                 "voxels RANSAC scores its hypotheses on, evenly spread (0: all); the inliers "
                 "are then taken from all voxels")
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
      .param_double("handle_front_band_m", d.handle_front_band, "m", 0.001, 1,
                    "the handle's centre is the median of its points this close to its front "
                    "(the bar or ball a gripper closes on)")
      .param_bool("refine_edges", d.refine_edges,
                  "place the sides on the leaf's depth steps (casing, wall, gap) instead of the "
                  "plane points' extent")
      .param_double("edge_step_m", d.edge_step, "m", 0.001, 0.5,
                    "offset from the leaf plane that ends the leaf")
      .param_double("edge_search", d.edge_search, "", 0.01, 1,
                    "fraction of the box size searched either side of each box side");
}

MeasurementParams read_measurement_params(const graph::Params& p) {
  MeasurementParams m;
  m.box_shrink = p.get_double("box_shrink");
  m.min_depth = p.get_double("min_depth_m");
  m.max_depth = p.get_double("max_depth_m");
  m.voxel_size = p.get_double("voxel_size_m");
  m.plane_threshold = p.get_double("plane_threshold_m");
  m.ransac_iterations = static_cast<int>(p.get_int("ransac_iterations"));
  m.ransac_sample = static_cast<int>(p.get_int("ransac_sample"));
  m.min_inlier_fraction = p.get_double("min_inlier_fraction");
  m.min_inliers = static_cast<int>(p.get_int("min_inliers"));
  m.outlier_neighbours = static_cast<int>(p.get_int("outlier_neighbours"));
  m.outlier_stddev = p.get_double("outlier_stddev");
  m.handle_min_offset = p.get_double("handle_min_offset_m");
  m.handle_max_offset = p.get_double("handle_max_offset_m");
  m.handle_front_band = p.get_double("handle_front_band_m");
  m.refine_edges = p.get_bool("refine_edges");
  m.edge_step = p.get_double("edge_step_m");
  m.edge_search = p.get_double("edge_search");
  if (m.max_depth <= m.min_depth)
    throw graph::NodeError("max_depth_m must be larger than min_depth_m");
  if (m.handle_max_offset <= m.handle_min_offset)
    throw graph::NodeError("handle_max_offset_m must be larger than handle_min_offset_m");
  return m;
}

}  // namespace lintel::fusion
