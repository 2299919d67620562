// Sample-consensus plane and line fitting shared by cloud.fit_plane and cloud.fit_line: the
// estimator choice (PCL's RANSAC, MSAC, RMSAC, MLESAC, LMedS, PROSAC), the model constraint,
// the least-squares refinement and the repeated "fit, remove inliers, fit again" loop.
// Light header (no PCL): the clouds are forward-declared in nodes/common/types.hpp.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "graph/node.hpp"
#include "nodes/common/cloud_models.hpp"
#include "nodes/common/types.hpp"

namespace lintel::cloud {

enum class SacEstimator { Ransac, Msac, Rmsac, Mlesac, Lmeds, Prosac };

// free: any orientation. parallel: the model is parallel to `axis` (a plane containing the
// axis direction, e.g. a wall for axis z; a line along the axis). perpendicular: the plane's
// normal is along `axis` (e.g. the floor for axis z); planes only.
enum class SacConstraint { Free, Parallel, Perpendicular };

struct SacOptions {
  SacEstimator estimator = SacEstimator::Ransac;
  SacConstraint constraint = SacConstraint::Free;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit length
  double eps_angle_rad = 0.087;
  double distance_threshold_m = 0.02;
  int max_iterations = 1000;
  double probability = 0.99;
  bool refine = true;
  int max_models = 1;
  int min_inliers = 10;
};

// Adds the parameters every sample-consensus node shares (estimator, thresholds, ...).
// `constraints` are the allowed values of `model`.
graph::SpecBuilder& add_sac_params(graph::SpecBuilder& builder,
                                   std::vector<std::string> constraints);
SacOptions sac_options(const graph::Params& params);

// Fits up to options.max_models planes to cloud[candidates], each on the candidates the
// previous ones left; stops at the first with fewer than min_inliers inliers. candidates
// must index finite points; their order is PROSAC's quality order (best first). Fewer than
// 3 candidates give no plane.
Planes fit_planes(const CloudXYZ& cloud, std::vector<int> candidates, const SacOptions& options);
// The same for lines (constraint free or parallel; at least 2 candidates).
Lines fit_lines(const CloudXYZ& cloud, std::vector<int> candidates, const SacOptions& options);

}  // namespace lintel::cloud
