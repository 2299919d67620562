// Fits planes by sample consensus: free, parallel to an axis (walls, door leaves: planes that
// contain z) or perpendicular to it (floor, table tops), with a selectable estimator (RANSAC,
// MSAC, RMSAC, MLESAC, LMedS, PROSAC) and a least-squares refinement on the inliers. Follows
// the laser paper (Rusu et al., section IV and Algorithm 1: one plane per Euclidean cluster
// of vertical-normal points, fitted with RMSAC; connect `clusters` for that); departs from it
// in that the estimator (default RANSAC), the axis constraint and the number of planes are
// parameters. As in the paper, clusters are fitted concurrently (tbb::parallel_for).
// Several planes are found one after another, each on the points the previous ones left.
// LMedS scores the median residual of all candidates, so it finds a plane only when that
// plane holds more than half of them (e.g. per cluster, or the floor of a room scan).
// NaN points are never used; fewer than 3 finite points give no plane.
// Inputs:  cloud      Cloud      any point type (CloudXYZINormal: PROSAC samples flat points first)
//          clusters   Clusters   optional: indices into cloud; fit per cluster
// Outputs: planes     Planes     plane coefficients (unit normal towards the frame origin),
//                                inlier indices into cloud, RMS distance
//          inliers    Cloud      same point type, inliers of all planes (plane order)
//          outliers   Cloud      same point type, finite points in no plane
// Params:  model free|parallel|perpendicular, axis [0,0,1], eps_angle_deg 5,
//          estimator ransac|msac|rmsac|mlesac|lmeds|prosac, distance_threshold_m 0.02,
//          max_iterations 1000, probability 0.99, refine true, min_inliers 10, max_planes 1
// Example:
//   - id: walls
//     type: cloud.fit_plane
//     params: {model: parallel, axis: [0, 0, 1], estimator: msac, distance_threshold_m: 0.02,
//              max_planes: 3}
//     inputs: {cloud: voxel.cloud}
#include <tbb/parallel_for.h>

#include <algorithm>

#include "nodes/cloud/dispatch.hpp"
#include "nodes/cloud/sac.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to fit"};
constexpr graph::Input<Clusters> kClusters{"clusters", "optional: fit each cluster on its own"};
constexpr graph::Output<Planes> kPlanes{"planes", "fitted planes, inliers index `cloud`"};
constexpr graph::Output<AnyCloud> kInliers{"inliers", "inlier points of all planes"};
constexpr graph::Output<AnyCloud> kOutliers{"outliers", "finite points in no plane"};

constexpr const char* kExample = R"(- id: walls
  type: cloud.fit_plane
  params: {model: parallel, axis: [0, 0, 1], estimator: msac, distance_threshold_m: 0.02,
           max_planes: 3}
  inputs: {cloud: voxel.cloud}
)";

// PROSAC draws from the front of the candidate list: with normals, flattest points first.
void sort_by_quality(const CloudXYZINormal& cloud, std::vector<int>& candidates) {
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
    const float ca = cloud[static_cast<std::size_t>(a)].curvature;
    const float cb = cloud[static_cast<std::size_t>(b)].curvature;
    return (std::isfinite(ca) ? ca : 1.0f) < (std::isfinite(cb) ? cb : 1.0f);
  });
}
template <class PointT>
void sort_by_quality(const pcl::PointCloud<PointT>&, std::vector<int>&) {}

class FitPlane final : public graph::Node {
 public:
  explicit FitPlane(const graph::Params& params)
      : options_(sac_options(params)), max_planes_(static_cast<int>(params.get_int("max_planes"))) {
    options_.max_models = max_planes_;
  }

  void process(graph::ProcessContext& ctx) override {
    const auto clusters = ctx.get(kClusters);
    visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
      const auto xyz = xyz_copy(cloud);
      std::vector<std::vector<int>> groups;
      if (clusters) {
        for (const auto& cluster : clusters->indices)
          groups.push_back(finite_members(cloud, cluster));
      } else {
        groups.push_back(finite_indices(cloud));
      }
      // Clusters are independent: fit them side by side (the paper's concurrent clusters),
      // then concatenate in cluster order so the result does not depend on scheduling.
      std::vector<Planes> per_group(groups.size());
      tbb::parallel_for(std::size_t{0}, groups.size(), [&](std::size_t g) {
        if (options_.estimator == SacEstimator::Prosac) sort_by_quality(cloud, groups[g]);
        per_group[g] = fit_planes(*xyz, std::move(groups[g]), options_);
      });
      Planes planes;
      for (Planes& group_planes : per_group)
        for (Plane& plane : group_planes) planes.push_back(std::move(plane));
      std::vector<int> in, out;
      std::vector<char> is_inlier(cloud.size(), 0);
      for (const Plane& plane : planes)
        for (int i : plane.inliers) {
          if (!is_inlier[static_cast<std::size_t>(i)]) in.push_back(i);
          is_inlier[static_cast<std::size_t>(i)] = 1;
        }
      for (int i : finite_indices(cloud))
        if (!is_inlier[static_cast<std::size_t>(i)]) out.push_back(i);
      ctx.set_packet(kInliers.name, cloud_packet(subset(cloud, in)));
      ctx.set_packet(kOutliers.name, cloud_packet(subset(cloud, out)));
      ctx.emplace(kPlanes, std::move(planes));
    });
  }

 private:
  template <class PointT>
  static std::vector<int> finite_members(const pcl::PointCloud<PointT>& cloud,
                                         const std::vector<int>& cluster) {
    std::vector<int> out;
    for (int i : cluster) {
      if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
        throw graph::NodeError("cluster index " + std::to_string(i) + " is outside the cloud of " +
                               std::to_string(cloud.size()) +
                               " points: feed `cloud` from the node that made the clusters");
      if (is_finite_point(cloud[static_cast<std::size_t>(i)])) out.push_back(i);
    }
    return out;
  }

  SacOptions options_;
  int max_planes_;
};

}  // namespace

graph::NodeSpec fit_plane_spec() {
  graph::SpecBuilder builder(
      "cloud.fit_plane",
      "Fits planes by sample consensus (free, parallel or perpendicular to an axis).");
  builder.input(kIn)
      .input(kClusters, /*optional=*/true)
      .output(kPlanes)
      .output(kInliers, std::string(kIn.name))
      .output(kOutliers, std::string(kIn.name));
  add_sac_params(builder, {"free", "parallel", "perpendicular"});
  return builder
      .param_int("max_planes", 1, "", 1, 1000,
                 "planes to extract one after another (per cluster when clusters are given)")
      .example(kExample)
      .make<FitPlane>();
}

}  // namespace lintel::cloud
