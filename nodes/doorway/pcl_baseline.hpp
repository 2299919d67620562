// The wheelchair paper's Algorithm 1 written the straightforward PCL way, as the paper's
// implementation did it (section III/IV: PCL 1.6, octree down-sampling, RANSAC plane fit,
// radius search along the wall): the benchmark's baseline and the tests' cross-check. Not
// used by any node. PCL-free header.
#pragma once

#include <Eigen/Core>

#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {

struct BaselineOptions {
  double voxel_leaf_m = 0.03;     // pcl::VoxelGrid leaf of the wall-fit cloud P
  double normal_radius_m = 0.08;  // pcl::NormalEstimation search radius
  double max_normal_z = 0.5;      // keep points whose normal is this close to horizontal (|n_z|)
  double march_step_m = 0.01;     // δ-sphere step along the wall (the paper's τ_done)
  double octree_resolution_m = 0.05;
};

// cloud: base frame. Walls: VoxelGrid -> NormalEstimation (vertical-surface points) ->
// SACSegmentation(SACMODEL_PARALLEL_PLANE, axis z) repeatedly; stripe: ProjectInliers +
// PassThrough; gaps: octree radiusSearch stepped along the wall; the opening tests are
// count_opening (doorway_detector.hpp), shared with the fast path. No find_end_gaps: a gap
// still open at the end of the march is dropped, as in the paper.
Doorways detect_doorways_pcl_baseline(const CloudXYZ& cloud, const Eigen::Vector2d& viewpoint,
                                      const DoorwayParams& params,
                                      const BaselineOptions& options = {});

}  // namespace lintel::doorway
