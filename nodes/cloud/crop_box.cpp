// Keeps the points inside an axis-aligned box [min, max] (or outside it, with negative).
// NaN points are always removed. Organised clouds come out unorganised unless
// keep_organized, which keeps width x height and writes NaN for removed points (so
// row-wise scans downstream still see the scan structure).
// Inputs:  cloud   Cloud   any point type
// Outputs: cloud   Cloud   same point type, kept points
// Params:  min [x,y,z] m (required), max [x,y,z] m (required), negative false,
//          keep_organized false
// Example:
//   - id: crop
//     type: cloud.crop_box
//     params: {min: [0.2, -2, -0.05], max: [5, 2, 2.2]}
//     inputs: {cloud: to_base.cloud}
#include <limits>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to crop"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "points kept (same point type as the input)"};

constexpr const char* kExample = R"(- id: crop
  type: cloud.crop_box
  params: {min: [0.2, -2, -0.05], max: [5, 2, 2.2]}
  inputs: {cloud: to_base.cloud}
)";

class CropBox final : public graph::Node {
 public:
  explicit CropBox(const graph::Params& params)
      : min_(to_vector(params.get_list("min"))),
        max_(to_vector(params.get_list("max"))),
        negative_(params.get_bool("negative")),
        keep_organized_(params.get_bool("keep_organized")) {
    for (int axis = 0; axis < 3; ++axis) {
      if (min_[axis] > max_[axis])
        throw graph::NodeError("min must not exceed max on every axis, but on " +
                               std::string(1, "xyz"[axis]) +
                               " min = " + std::to_string(min_[axis]) +
                               " m > max = " + std::to_string(max_[axis]) + " m");
    }
  }

  void process(graph::ProcessContext& ctx) override {
    ctx.set_packet(kOut.name,
                   visit_cloud_or_normals(*ctx.packet(kIn.name), [this](const auto& cloud) {
                     return cloud_packet(crop(cloud));
                   }));
  }

 private:
  static Eigen::Vector3d to_vector(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

  template <class PointT>
  bool keep(const PointT& p) const {
    if (!is_finite_point(p)) return false;
    const bool inside = p.x >= min_.x() && p.x <= max_.x() && p.y >= min_.y() && p.y <= max_.y() &&
                        p.z >= min_.z() && p.z <= max_.z();
    return inside != negative_;
  }

  template <class PointT>
  std::shared_ptr<pcl::PointCloud<PointT>> crop(const pcl::PointCloud<PointT>& cloud) const {
    auto out = empty_like(cloud);
    if (keep_organized_ && cloud.height > 1) {
      *out = cloud;
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (auto& p : out->points) {
        if (keep(p)) continue;
        out->is_dense = false;
        p.x = p.y = p.z = nan;
      }
      return out;
    }
    out->reserve(cloud.size());
    for (const auto& p : cloud) {
      if (keep(p)) out->push_back(p);  // push_back keeps width = size, height = 1
    }
    out->is_dense = true;
    return out;
  }

  Eigen::Vector3d min_, max_;
  bool negative_;
  bool keep_organized_;
};

}  // namespace

graph::NodeSpec crop_box_spec() {
  return graph::SpecBuilder("cloud.crop_box", "Keeps the points inside (or outside) a box.")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .param_list("min", std::nullopt, 3, "m", "lower corner [x, y, z] of the box")
      .param_list("max", std::nullopt, 3, "m", "upper corner [x, y, z] of the box")
      .param_bool("negative", false, "keep the points outside the box instead")
      .param_bool("keep_organized", false,
                  "organised clouds keep width x height, with NaN for removed points")
      .example(kExample)
      .make<CropBox>();
}

}  // namespace lintel::cloud
