// Groups points into clusters whose members are chained by neighbours closer than
// tolerance_m (laser paper, Rusu et al., section IV and Algorithm 1: the vertical-normal
// points are broken into Euclidean clusters by region growing, one door candidate each)
// and, with max_normal_angle_deg > 0, whose neighbouring normals differ by at most that angle (a
// conditional Euclidean clustering: smooth surfaces split at creases such as a wall meeting
// a door frame). Normals are taken as unoriented. Departs from pcl::EuclideanClusterExtraction
// in that one region growing with a k-d tree serves both cases and NaN normals are skipped.
// The output cloud holds the clustered points, cluster after cluster (largest first); the
// Clusters indices refer to that output cloud, so downstream nodes take both from here.
// Inputs:  cloud      Cloud      any point type (CloudXYZINormal for the normal condition)
// Outputs: cloud      Cloud      same point type, clustered points in cluster order
//          clusters   Clusters   index lists into the output cloud, largest first
// Params:  tolerance_m 0.05, min_points 10, max_points 1000000, max_normal_angle_deg 0 (off)
// Example:
//   - id: clusters
//     type: cloud.euclidean_clusters
//     params: {tolerance_m: 0.05, min_points: 50, max_normal_angle_deg: 20}
//     inputs: {cloud: vertical.cloud}
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <numeric>

#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to cluster"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "clustered points, cluster after cluster"};
constexpr graph::Output<Clusters> kClusters{"clusters", "index lists into the output cloud"};

constexpr const char* kExample = R"(- id: clusters
  type: cloud.euclidean_clusters
  params: {tolerance_m: 0.05, min_points: 50, max_normal_angle_deg: 20}
  inputs: {cloud: vertical.cloud}
)";

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class EuclideanClusters final : public graph::Node {
 public:
  explicit EuclideanClusters(const graph::Params& params)
      : tolerance_m_(params.get_double("tolerance_m")),
        min_points_(static_cast<std::size_t>(params.get_int("min_points"))),
        max_points_(static_cast<std::size_t>(params.get_int("max_points"))),
        max_normal_angle_deg_(params.get_double("max_normal_angle_deg")) {
    if (min_points_ > max_points_)
      throw graph::NodeError("min_points " + std::to_string(min_points_) + " exceeds max_points " +
                             std::to_string(max_points_) +
                             "; lower min_points or raise max_points");
  }

  void process(graph::ProcessContext& ctx) override {
    visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
      std::vector<std::vector<int>> groups = cluster(cloud);
      std::vector<int> order;
      Clusters clusters;
      for (auto& group : groups) {
        std::vector<int> local(group.size());
        std::iota(local.begin(), local.end(), static_cast<int>(order.size()));
        order.insert(order.end(), group.begin(), group.end());
        clusters.indices.push_back(std::move(local));
      }
      ctx.set_packet(kOut.name, cloud_packet(subset(cloud, order)));
      ctx.emplace(kClusters, std::move(clusters));
    });
  }

 private:
  template <class PointT>
  std::vector<std::vector<int>> cluster(const pcl::PointCloud<PointT>& cloud) const {
    constexpr bool kHasNormals = std::is_same_v<PointT, pcl::PointXYZINormal>;
    if (max_normal_angle_deg_ > 0 && !kHasNormals)
      throw graph::NodeError(
          "max_normal_angle_deg > 0 needs normals, but the cloud has none: feed it from "
          "cloud.normals (or cloud.normal_filter), or set max_normal_angle_deg: 0");
    const bool use_normals = kHasNormals && max_normal_angle_deg_ > 0;
    const float min_cos = static_cast<float>(std::cos(max_normal_angle_deg_ * kDegToRad));

    std::vector<int> seeds;
    for (int i : finite_indices(cloud)) {
      if constexpr (kHasNormals) {
        if (use_normals && !cloud[static_cast<std::size_t>(i)].getNormalVector3fMap().allFinite())
          continue;
      }
      seeds.push_back(i);
    }
    std::vector<std::vector<int>> groups;
    if (seeds.empty()) return groups;
    const auto xyz = xyz_copy(cloud);
    pcl::search::KdTree<pcl::PointXYZ> tree;
    tree.setInputCloud(xyz, std::make_shared<pcl::Indices>(seeds.begin(), seeds.end()));

    std::vector<char> visited(cloud.size(), 0);
    pcl::Indices neighbours;
    std::vector<float> distances;
    for (int seed : seeds) {
      if (visited[static_cast<std::size_t>(seed)]) continue;
      std::vector<int> group{seed};
      visited[static_cast<std::size_t>(seed)] = 1;
      for (std::size_t head = 0; head < group.size(); ++head) {
        const int current = group[head];
        tree.radiusSearch((*xyz)[static_cast<std::size_t>(current)], tolerance_m_, neighbours,
                          distances);
        for (int neighbour : neighbours) {
          const auto n = static_cast<std::size_t>(neighbour);
          if (visited[n]) continue;
          if constexpr (kHasNormals) {
            if (use_normals &&
                std::abs(cloud[n].getNormalVector3fMap().dot(
                    cloud[static_cast<std::size_t>(current)].getNormalVector3fMap())) < min_cos)
              continue;  // not visited: another path may still reach it
          }
          visited[n] = 1;
          group.push_back(neighbour);
        }
      }
      if (group.size() < min_points_ || group.size() > max_points_) continue;
      std::sort(group.begin(), group.end());
      groups.push_back(std::move(group));
    }
    std::stable_sort(groups.begin(), groups.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    return groups;
  }

  double tolerance_m_;
  std::size_t min_points_;
  std::size_t max_points_;
  double max_normal_angle_deg_;
};

}  // namespace

graph::NodeSpec euclidean_clusters_spec() {
  return graph::SpecBuilder("cloud.euclidean_clusters",
                            "Euclidean clustering, optionally split where normals turn.")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .output(kClusters)
      .param_double("tolerance_m", 0.05, "m", 1e-4, 10.0,
                    "largest gap between neighbours of a cluster")
      .param_int("min_points", 10, "points", 1, 100'000'000, "smaller clusters are dropped")
      .param_int("max_points", 1'000'000, "points", 1, 100'000'000, "larger clusters are dropped")
      .param_double("max_normal_angle_deg", 0.0, "deg", 0.0, 90.0,
                    "neighbours join only if their normals differ by at most this (0: off; "
                    "needs a CloudXYZINormal)")
      .example(kExample)
      .make<EuclideanClusters>();
}

}  // namespace lintel::cloud
