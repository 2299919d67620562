// Removes sparse outliers (generic preprocessing; none of the five papers prescribes it):
// statistical drops points whose mean distance to their mean_k nearest neighbours is above
// mean + stddev_mul * sigma of all such distances;
// radius drops points with fewer than min_neighbors others within radius_m
// (pcl::StatisticalOutlierRemoval, pcl::RadiusOutlierRemoval, run on coordinates). NaN points
// are dropped; fewer than 2 finite points give an empty cloud (nothing to compare with).
// The output is unorganised.
// Inputs:  cloud   Cloud   any point type
// Outputs: cloud   Cloud   same point type, kept points
// Params:  method statistical|radius, mean_k 20, stddev_mul 1.0, radius_m 0.05,
//          min_neighbors 2
// Example:
//   - id: denoise
//     type: cloud.outlier_removal
//     params: {method: statistical, mean_k: 20, stddev_mul: 2.0}
//     inputs: {cloud: voxel.cloud}
#include <pcl/filters/radius_outlier_removal.h>
#include <pcl/filters/statistical_outlier_removal.h>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to clean"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "points kept (same point type as the input)"};

constexpr const char* kExample = R"(- id: denoise
  type: cloud.outlier_removal
  params: {method: statistical, mean_k: 20, stddev_mul: 2.0}
  inputs: {cloud: voxel.cloud}
)";

class OutlierRemoval final : public graph::Node {
 public:
  explicit OutlierRemoval(const graph::Params& params)
      : statistical_(params.get_string("method") == "statistical"),
        mean_k_(static_cast<int>(params.get_int("mean_k"))),
        stddev_mul_(params.get_double("stddev_mul")),
        radius_m_(params.get_double("radius_m")),
        min_neighbors_(static_cast<int>(params.get_int("min_neighbors"))) {}

  void process(graph::ProcessContext& ctx) override {
    ctx.set_packet(kOut.name,
                   visit_cloud_or_normals(*ctx.packet(kIn.name), [this](const auto& cloud) {
                     const std::vector<int> finite = finite_indices(cloud);
                     if (finite.size() < 2) return cloud_packet(empty_like(cloud));
                     return cloud_packet(subset(cloud, kept(xyz_copy(cloud), finite)));
                   }));
  }

 private:
  std::vector<int> kept(const CloudXYZ::ConstPtr& xyz, const std::vector<int>& finite) const {
    const auto indices = std::make_shared<pcl::Indices>(finite.begin(), finite.end());
    pcl::Indices out;
    if (statistical_) {
      pcl::StatisticalOutlierRemoval<pcl::PointXYZ> filter;
      filter.setInputCloud(xyz);
      filter.setIndices(indices);
      filter.setMeanK(mean_k_);
      filter.setStddevMulThresh(stddev_mul_);
      filter.filter(out);
    } else {
      pcl::RadiusOutlierRemoval<pcl::PointXYZ> filter;
      filter.setInputCloud(xyz);
      filter.setIndices(indices);
      filter.setRadiusSearch(radius_m_);
      filter.setMinNeighborsInRadius(min_neighbors_);
      filter.filter(out);
    }
    return std::vector<int>(out.begin(), out.end());
  }

  bool statistical_;
  int mean_k_;
  double stddev_mul_;
  double radius_m_;
  int min_neighbors_;
};

}  // namespace

graph::NodeSpec outlier_removal_spec() {
  return graph::SpecBuilder("cloud.outlier_removal", "Statistical or radius outlier removal.")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .param_enum("method", "statistical", {"statistical", "radius"},
                  "statistical: mean neighbour distance test; radius: neighbour count test")
      .param_int("mean_k", 20, "points", 1, 10000, "neighbours per point (statistical)")
      .param_double("stddev_mul", 1.0, "", 0.0, 100.0,
                    "points beyond mean + stddev_mul * sigma are removed (statistical)")
      .param_double("radius_m", 0.05, "m", 1e-4, 10.0, "neighbourhood radius (radius)")
      .param_int("min_neighbors", 2, "points", 1, 100000,
                 "neighbours needed within radius_m (radius)")
      .example(kExample)
      .make<OutlierRemoval>();
}

}  // namespace lintel::cloud
