// PCA oriented bounding box of a cloud or of each cluster: axes are the eigenvectors of the
// points' covariance (major first, right-handed), extents the full spread of the points along
// them, centre the middle of that spread (not the centroid). With upright, the third axis is
// fixed to z and PCA runs on x, y only, so boxes of doors and furniture stand on the floor.
// Generic geometry (no paper section); the laser paper (Rusu et al., section IV) checks
// door candidates by their width and height, which these extents give per cluster.
// Clusters with fewer than min_points finite points give no box.
// Inputs:  cloud      Cloud           any point type
//          clusters   Clusters        optional: indices into cloud; one box per cluster
// Outputs: boxes      OrientedBoxes   one box per cluster (or one for the whole cloud)
// Params:  upright false, min_points 3
// Example:
//   - id: boxes
//     type: cloud.oriented_box
//     params: {upright: true}
//     inputs: {cloud: clusters.cloud, clusters: clusters.clusters}
#include <Eigen/Eigenvalues>

#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to box"};
constexpr graph::Input<Clusters> kClusters{"clusters", "optional: one box per cluster"};
constexpr graph::Output<OrientedBoxes> kOut{"boxes", "PCA oriented boxes"};

constexpr const char* kExample = R"(- id: boxes
  type: cloud.oriented_box
  params: {upright: true}
  inputs: {cloud: clusters.cloud, clusters: clusters.clusters}
)";

// Eigenvectors of the covariance of `points`, major axis first, as a rotation (det +1).
Eigen::Matrix3d principal_axes(const std::vector<Eigen::Vector3d>& points, bool upright) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  Eigen::Matrix3d R;
  if (upright) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(covariance.topLeftCorner<2, 2>());
    const Eigen::Vector2d major = solver.eigenvectors().col(1);  // ascending eigenvalues
    R.col(0) = Eigen::Vector3d(major.x(), major.y(), 0);
    R.col(2) = Eigen::Vector3d::UnitZ();
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    R.col(0) = solver.eigenvectors().col(2);
    R.col(2) = solver.eigenvectors().col(0);
  }
  R.col(1) = R.col(2).cross(R.col(0));
  return R;
}

OrientedBox box_of(const std::vector<Eigen::Vector3d>& points, bool upright) {
  OrientedBox box;
  box.rotation = principal_axes(points, upright);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::max());
  Eigen::Vector3d hi = -lo;
  for (const auto& p : points) {
    const Eigen::Vector3d local = box.rotation.transpose() * p;
    lo = lo.cwiseMin(local);
    hi = hi.cwiseMax(local);
  }
  box.center = box.rotation * (0.5 * (lo + hi));
  box.extents = hi - lo;
  box.point_count = static_cast<int>(points.size());
  return box;
}

class OrientedBoxNode final : public graph::Node {
 public:
  explicit OrientedBoxNode(const graph::Params& params)
      : upright_(params.get_bool("upright")),
        min_points_(static_cast<std::size_t>(params.get_int("min_points"))) {}

  void process(graph::ProcessContext& ctx) override {
    const auto clusters = ctx.get(kClusters);
    OrientedBoxes boxes;
    visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
      auto add = [&](const auto& indices) {
        std::vector<Eigen::Vector3d> points;
        for (int i : indices) {
          if (i < 0 || static_cast<std::size_t>(i) >= cloud.size())
            throw graph::NodeError("cluster index " + std::to_string(i) +
                                   " is outside the cloud: feed `cloud` from the node that made "
                                   "the clusters");
          const auto& p = cloud[static_cast<std::size_t>(i)];
          if (is_finite_point(p)) points.push_back(p.getVector3fMap().template cast<double>());
        }
        if (points.size() >= min_points_) boxes.push_back(box_of(points, upright_));
      };
      if (clusters) {
        for (const auto& cluster : clusters->indices) add(cluster);
      } else {
        add(finite_indices(cloud));
      }
    });
    ctx.emplace(kOut, std::move(boxes));
  }

 private:
  bool upright_;
  std::size_t min_points_;
};

}  // namespace

graph::NodeSpec oriented_box_spec() {
  return graph::SpecBuilder("cloud.oriented_box", "PCA oriented bounding box per cloud or cluster.")
      .input(kIn)
      .input(kClusters, /*optional=*/true)
      .output(kOut)
      .param_bool("upright", false, "keep the third axis on z (PCA in x, y only)")
      .param_int("min_points", 3, "points", 1, 100'000'000,
                 "clusters with fewer finite points give no box")
      .example(kExample)
      .make<OrientedBoxNode>();
}

}  // namespace lintel::cloud
