// Replaces the points in each cubic voxel of side leaf_m by their centroid (pcl::VoxelGrid;
// intensity and colour are averaged too). NaN points are skipped; the output is
// unorganised. Voxels with fewer than min_points_per_voxel points are dropped (a cheap
// outlier filter). Normals (CloudXYZINormal) are averaged and renormalised.
// pcl::VoxelGrid silently returns its input unchanged when the voxel count of the extent
// overflows its 32-bit index; this node detects that case and fails the frame instead,
// naming extent and leaf, so a too-small leaf is never mistaken for a downsampled cloud.
// Inputs:  cloud   Cloud   any point type
// Outputs: cloud   Cloud   same point type, one point per occupied voxel
// Params:  leaf_m 0.02 m, min_points_per_voxel 1
// Example:
//   - id: voxel
//     type: cloud.voxel_downsample
//     params: {leaf_m: 0.02}
//     inputs: {cloud: crop.cloud}
#include <pcl/filters/voxel_grid.h>

#include <cstdint>
#include <limits>
#include <sstream>
#include <type_traits>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to downsample"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "voxel centroids (same point type as the input)"};

constexpr const char* kExample = R"(- id: voxel
  type: cloud.voxel_downsample
  params: {leaf_m: 0.02}
  inputs: {cloud: crop.cloud}
)";

class VoxelDownsample final : public graph::Node {
 public:
  explicit VoxelDownsample(const graph::Params& params)
      : leaf_m_(params.get_double("leaf_m")),
        min_points_per_voxel_(static_cast<unsigned>(params.get_int("min_points_per_voxel"))) {}

  void process(graph::ProcessContext& ctx) override {
    ctx.set_packet(kOut.name,
                   visit_cloud_or_normals(*ctx.packet(kIn.name), [this](const auto& cloud) {
                     return cloud_packet(downsample(cloud));
                   }));
  }

 private:
  template <class PointT>
  std::shared_ptr<pcl::PointCloud<PointT>> downsample(const pcl::PointCloud<PointT>& cloud) const {
    auto finite_indices = std::make_shared<pcl::Indices>();
    finite_indices->reserve(cloud.size());
    Eigen::Array3f lo = Eigen::Array3f::Constant(std::numeric_limits<float>::max());
    Eigen::Array3f hi = Eigen::Array3f::Constant(std::numeric_limits<float>::lowest());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const PointT& p = cloud[i];
      if (!is_finite_point(p)) continue;
      finite_indices->push_back(static_cast<pcl::index_t>(i));
      lo = lo.min(p.getArray3fMap());
      hi = hi.max(p.getArray3fMap());
    }
    if (finite_indices->empty()) return empty_like(cloud);
    check_voxel_count(lo, hi);

    pcl::VoxelGrid<PointT> grid;
    // VoxelGrid wants a shared pointer; aliasing the caller's cloud avoids a copy.
    grid.setInputCloud(
        typename pcl::PointCloud<PointT>::ConstPtr(&cloud, [](const pcl::PointCloud<PointT>*) {}));
    grid.setIndices(finite_indices);
    const auto leaf = static_cast<float>(leaf_m_);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setMinimumPointsNumberPerVoxel(min_points_per_voxel_);
    auto out = empty_like(cloud);
    grid.filter(*out);
    if constexpr (std::is_same_v<PointT, pcl::PointXYZINormal>) {
      // The centroid of unit normals is shorter than 1 (and ~0 where they disagree).
      for (PointT& p : out->points) {
        const float length = p.getNormalVector3fMap().norm();
        if (length > 1e-6f) p.getNormalVector3fMap() /= length;
      }
    }
    return out;
  }

  // The same arithmetic as pcl::VoxelGrid::applyFilter (float inverse leaf, int64 counts),
  // so this check fires exactly when VoxelGrid would give up.
  void check_voxel_count(const Eigen::Array3f& lo, const Eigen::Array3f& hi) const {
    const float inverse_leaf = 1.0f / static_cast<float>(leaf_m_);
    std::int64_t voxels = 1;
    for (int axis = 0; axis < 3; ++axis)
      voxels *= static_cast<std::int64_t>((hi[axis] - lo[axis]) * inverse_leaf) + 1;
    if (voxels <= static_cast<std::int64_t>(std::numeric_limits<std::int32_t>::max())) return;
    std::ostringstream message;
    message << "leaf_m " << leaf_m_ << " m is too small for the cloud's extent "
            << (hi - lo).transpose() << " m (" << voxels
            << " voxels overflow pcl::VoxelGrid's 32-bit index, and it would return the cloud "
               "unchanged); use a larger leaf_m or crop the cloud first";
    throw graph::NodeError(message.str());
  }

  double leaf_m_;
  unsigned min_points_per_voxel_;
};

}  // namespace

graph::NodeSpec voxel_downsample_spec() {
  return graph::SpecBuilder("cloud.voxel_downsample",
                            "Replaces the points of each voxel by their centroid.")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .param_double("leaf_m", 0.02, "m", 1e-4, 10.0, "voxel side length")
      .param_int("min_points_per_voxel", 1, "points", 1, 1'000'000,
                 "voxels with fewer points are dropped")
      .example(kExample)
      .make<VoxelDownsample>();
}

}  // namespace lintel::cloud
