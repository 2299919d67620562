// Fits 3D lines by sample consensus, free or parallel to an axis (door frame edges, the
// vertical edges of a leaf), with the same estimators and least-squares refinement as
// cloud.fit_plane (laser paper, Rusu et al., section IV: "fit the two best vertical lines in
// each 2D polygon" to get the two door edges; here on any points, e.g. hull vertices or a
// leaf's plane outliers, and with the estimator a parameter). Several lines are found one
// after another on the points the previous ones left. NaN points are never used; fewer than
// 2 finite points give no line.
// Inputs:  cloud      Cloud      any point type
//          clusters   Clusters   optional: indices into cloud; fit per cluster
// Outputs: lines      Lines      point, unit direction (along `axis` when not perpendicular
//                                to it), inlier indices into cloud, RMS distance
//          inliers    Cloud      same point type, inliers of all lines (line order)
// Params:  model free|parallel, axis [0,0,1], eps_angle_deg 5, estimator ransac|msac|rmsac|
//          mlesac|lmeds|prosac, distance_threshold_m 0.02, max_iterations 1000,
//          probability 0.99, refine true, min_inliers 10, max_lines 1
// Example:
//   - id: edges
//     type: cloud.fit_line
//     params: {model: parallel, axis: [0, 0, 1], distance_threshold_m: 0.01, max_lines: 2}
//     inputs: {cloud: leaf.outliers}
#include "nodes/cloud/dispatch.hpp"
#include "nodes/cloud/sac.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to fit"};
constexpr graph::Input<Clusters> kClusters{"clusters", "optional: fit each cluster on its own"};
constexpr graph::Output<Lines> kLines{"lines", "fitted lines, inliers index `cloud`"};
constexpr graph::Output<AnyCloud> kInliers{"inliers", "inlier points of all lines"};

constexpr const char* kExample = R"(- id: edges
  type: cloud.fit_line
  params: {model: parallel, axis: [0, 0, 1], distance_threshold_m: 0.01, max_lines: 2}
  inputs: {cloud: leaf.outliers}
)";

class FitLine final : public graph::Node {
 public:
  explicit FitLine(const graph::Params& params) : options_(sac_options(params)) {
    options_.max_models = static_cast<int>(params.get_int("max_lines"));
  }

  void process(graph::ProcessContext& ctx) override {
    const auto clusters = ctx.get(kClusters);
    visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
      const auto xyz = xyz_copy(cloud);
      std::vector<std::vector<int>> groups;
      if (clusters) {
        for (const auto& cluster : clusters->indices) {
          std::vector<int> members;
          for (int i : cluster) {
            if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
              throw graph::NodeError("cluster index " + std::to_string(i) +
                                     " is outside the cloud: feed `cloud` from the node that "
                                     "made the clusters");
            if (is_finite_point(cloud[static_cast<std::size_t>(i)])) members.push_back(i);
          }
          groups.push_back(std::move(members));
        }
      } else {
        groups.push_back(finite_indices(cloud));
      }
      Lines lines;
      std::vector<int> inliers;
      for (auto& group : groups)
        for (Line& line : fit_lines(*xyz, std::move(group), options_)) {
          inliers.insert(inliers.end(), line.inliers.begin(), line.inliers.end());
          lines.push_back(std::move(line));
        }
      ctx.set_packet(kInliers.name, cloud_packet(subset(cloud, inliers)));
      ctx.emplace(kLines, std::move(lines));
    });
  }

 private:
  SacOptions options_;
};

}  // namespace

graph::NodeSpec fit_line_spec() {
  graph::SpecBuilder builder("cloud.fit_line",
                             "Fits 3D lines by sample consensus (free or parallel to an axis).");
  builder.input(kIn)
      .input(kClusters, /*optional=*/true)
      .output(kLines)
      .output(kInliers, std::string(kIn.name));
  add_sac_params(builder, {"free", "parallel"});
  return builder
      .param_int("max_lines", 1, "", 1, 1000,
                 "lines to extract one after another (per cluster when clusters are given)")
      .example(kExample)
      .make<FitLine>();
}

}  // namespace lintel::cloud
