// The door measurement's parameters (section 2.4, MeasurementParams) as node parameters: one
// set of names, defaults, ranges and docs for every node that measures doors
// (fusion.measure_door, fusion.door_tracker), and one reader with the cross-checks.
#pragma once

#include "graph/node.hpp"
#include "nodes/fusion/door_measurement.hpp"

namespace lintel::fusion {

// Adds the measurement parameters to `spec` (box_shrink, min_depth_m, max_depth_m,
// voxel_size_m, plane_threshold_m, ransac_iterations, min_inlier_fraction, min_inliers,
// outlier_neighbours, outlier_stddev, handle_min_offset_m, handle_max_offset_m, refine_edges,
// edge_step_m, edge_search).
void add_measurement_params(graph::SpecBuilder& spec);

// Reads them back. Throws graph::NodeError when max_depth_m <= min_depth_m or
// handle_max_offset_m <= handle_min_offset_m.
MeasurementParams read_measurement_params(const graph::Params& p);

}  // namespace lintel::fusion
