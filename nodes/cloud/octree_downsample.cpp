// Downsamples with an octree (pcl::octree::OctreePointCloudPointVector): one point per
// occupied leaf of side resolution_m, either the centroid of the leaf's points (all fields
// averaged, normals renormalised) or the input point nearest that centroid (mode nearest:
// keeps measured points and exact colours, unlike cloud.voxel_downsample). The octree's
// cube starts at the cloud's bounding-box corner, so leaves are aligned to the data rather
// than to multiples of the leaf as in pcl::VoxelGrid, and its depth grows with the extent,
// so there is no 32-bit voxel-count limit. NaN points are skipped; output is unorganised.
// The laser paper (Rusu et al., section IV) downsamples "using a fast octree structure";
// it does not say which point represents a leaf, so both choices are offered.
// Inputs:  cloud   Cloud   any point type
// Outputs: cloud   Cloud   same point type, one point per occupied leaf
// Params:  resolution_m 0.02, mode centroid|nearest, min_points_per_leaf 1
// Example:
//   - id: octree
//     type: cloud.octree_downsample
//     params: {resolution_m: 0.02, mode: nearest}
//     inputs: {cloud: crop.cloud}
#include <pcl/common/centroid.h>
#include <pcl/octree/octree_pointcloud_pointvector.h>

#include <limits>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to downsample"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "one point per occupied octree leaf"};

constexpr const char* kExample = R"(- id: octree
  type: cloud.octree_downsample
  params: {resolution_m: 0.02, mode: nearest}
  inputs: {cloud: crop.cloud}
)";

class OctreeDownsample final : public graph::Node {
 public:
  explicit OctreeDownsample(const graph::Params& params)
      : resolution_m_(params.get_double("resolution_m")),
        nearest_(params.get_string("mode") == "nearest"),
        min_points_(static_cast<std::size_t>(params.get_int("min_points_per_leaf"))) {}

  void process(graph::ProcessContext& ctx) override {
    ctx.set_packet(kOut.name,
                   visit_cloud_or_normals(*ctx.packet(kIn.name), [this](const auto& cloud) {
                     return cloud_packet(downsample(cloud));
                   }));
  }

 private:
  // Per-leaf index lists, built on coordinates only (one octree instantiation).
  std::vector<pcl::Indices> leaves(const CloudXYZ::ConstPtr& xyz,
                                   const std::vector<int>& finite) const {
    pcl::octree::OctreePointCloudPointVector<pcl::PointXYZ> octree(resolution_m_);
    octree.setInputCloud(xyz, std::make_shared<const pcl::Indices>(finite.begin(), finite.end()));
    octree.addPointsFromInputCloud();
    std::vector<pcl::Indices> out;
    for (auto it = octree.leaf_depth_begin(); it != octree.leaf_depth_end(); ++it) {
      pcl::Indices members;
      it.getLeafContainer().getPointIndices(members);
      if (members.size() >= min_points_) out.push_back(std::move(members));
    }
    return out;
  }

  template <class PointT>
  std::shared_ptr<pcl::PointCloud<PointT>> downsample(const pcl::PointCloud<PointT>& cloud) const {
    auto out = empty_like(cloud);
    const std::vector<int> finite = finite_indices(cloud);
    if (finite.empty()) return out;
    const std::vector<pcl::Indices> groups = leaves(xyz_copy(cloud), finite);
    out->reserve(groups.size());
    for (const pcl::Indices& members : groups) {
      PointT centroid;
      pcl::computeCentroid(cloud, members, centroid);
      if (nearest_) {
        float best = std::numeric_limits<float>::max();
        int chosen = members.front();
        for (int i : members) {
          const float d =
              (cloud[static_cast<std::size_t>(i)].getVector3fMap() - centroid.getVector3fMap())
                  .squaredNorm();
          if (d < best) best = d, chosen = i;
        }
        out->push_back(cloud[static_cast<std::size_t>(chosen)]);
        continue;
      }
      if constexpr (std::is_same_v<PointT, pcl::PointXYZINormal>) {
        const float norm = centroid.getNormalVector3fMap().norm();
        if (std::isfinite(norm) && norm > 1e-6f) centroid.getNormalVector3fMap() /= norm;
      }
      out->push_back(centroid);
    }
    return out;
  }

  double resolution_m_;
  bool nearest_;
  std::size_t min_points_;
};

}  // namespace

graph::NodeSpec octree_downsample_spec() {
  return graph::SpecBuilder("cloud.octree_downsample",
                            "Octree downsampling: one centroid (or nearest point) per leaf.")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .param_double("resolution_m", 0.02, "m", 1e-4, 10.0, "octree leaf side length")
      .param_enum("mode", "centroid", {"centroid", "nearest"},
                  "centroid: mean of the leaf's points; nearest: the input point closest to it")
      .param_int("min_points_per_leaf", 1, "points", 1, 1'000'000,
                 "leaves with fewer points are dropped")
      .example(kExample)
      .make<OctreeDownsample>();
}

}  // namespace lintel::cloud
