// Maps every point through a rigid transform: out = T * p (or T^-1 * p with invert), e.g.
// sensor-frame points into the base frame with T_base_sensor. NaN points stay NaN and
// organised clouds keep width x height; other fields (intensity, colour) are copied, and
// normals (CloudXYZINormal) are rotated with the points.
// Inputs:  cloud       Cloud   any point type
//          transform   Pose    T_<to>_<from>, mapping points from the cloud's frame
// Outputs: cloud       Cloud   same point type, transformed points
// Params:  invert false
// Example:
//   - id: to_base
//     type: cloud.transform
//     inputs: {cloud: source.cloud, transform: source.T_base_sensor}
#include <type_traits>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

// A copy of the cloud (all fields) with x, y, z mapped through T in double precision.
// pcl::transformPointCloud with a double transform takes a scalar path that was ~10x slower
// than this loop on 640x480 clouds; NaN points stay NaN either way.
template <class PointT>
std::shared_ptr<pcl::PointCloud<PointT>> transformed(const pcl::PointCloud<PointT>& cloud,
                                                     const Eigen::Affine3d& T) {
  auto out = std::make_shared<pcl::PointCloud<PointT>>(cloud);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d t = T.translation();
  for (PointT& p : out->points) {
    const Eigen::Vector3d q = R * p.getVector3fMap().template cast<double>() + t;
    p.getVector3fMap() = q.cast<float>();
    if constexpr (std::is_same_v<PointT, pcl::PointXYZINormal>)
      p.getNormalVector3fMap() =
          (R * p.getNormalVector3fMap().template cast<double>()).template cast<float>();
  }
  return out;
}

constexpr graph::Input<AnyCloud> kIn{"cloud", "points in the transform's `from` frame"};
constexpr graph::Input<Pose> kTransform{"transform", "T_to_from applied to every point"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "points in the `to` frame (same point type)"};

constexpr const char* kExample = R"(- id: to_base
  type: cloud.transform
  inputs: {cloud: source.cloud, transform: source.T_base_sensor}
)";

class Transform final : public graph::Node {
 public:
  explicit Transform(const graph::Params& params) : invert_(params.get_bool("invert")) {}

  void process(graph::ProcessContext& ctx) override {
    const auto pose = ctx.get(kTransform);
    const Eigen::Isometry3d T = invert_ ? pose->T.inverse() : pose->T;
    // Compute in double: poses far from the origin (world frame) would lose millimetres in
    // float before the result is rounded to float once.
    const Eigen::Affine3d affine(T.matrix());
    ctx.set_packet(kOut.name, visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
                     if (cloud.empty())
                       return cloud_packet(empty_like(cloud));  // PCL would log a warning
                     return cloud_packet(transformed(cloud, affine));
                   }));
  }

 private:
  bool invert_;
};

}  // namespace

graph::NodeSpec transform_spec() {
  return graph::SpecBuilder("cloud.transform", "Applies a rigid transform to every point.")
      .input(kIn)
      .input(kTransform)
      .output(kOut, std::string(kIn.name))
      .param_bool("invert", false, "apply the inverse transform (T^-1 * p)")
      .example(kExample)
      .make<Transform>();
}

}  // namespace lintel::cloud
