// Estimates a unit normal and the surface curvature at every point by PCA of its neighbours
// (radius or k nearest, pcl::NormalEstimation) or, for organised clouds, from integral
// images (pcl::IntegralImageNormalEstimation, Holzer et al. 2012), which is what the design
// prefers on organised depth data. Normals are flipped towards the sensor (the translation of
// `sensor_pose` when connected, else `viewpoint`). Follows the laser paper (Rusu et al.,
// section IV: a least-squares plane to each point's neighbourhood, normals oriented so that
// n . (v - p) > 0 for the viewpoint v); departs from it in taking the neighbours from the
// cloud it is given (the paper estimates at the octree-downsampled points with neighbours
// from the full cloud) and in offering k-nearest and integral-image neighbourhoods.
// The output has the input's size and organisation; points without an estimable normal
// (NaN, or too few neighbours) get NaN normal and curvature. Intensity is copied from XYZI
// clouds (0 otherwise).
// Integral images treat z as depth: with `sensor_pose` connected the cloud is taken to be in
// the base frame, mapped into the sensor frame for the estimation and the normals rotated
// back; without it the cloud must be in the sensor's optical frame.
// Inputs:  cloud         Cloud             any point type
//          sensor_pose   Pose              optional: T_base_sensor (viewpoint, integral frame)
// Outputs: cloud         CloudXYZINormal   points with normals and curvature
// Params:  method radius|knn|integral_image, radius_m 0.05, k 20, viewpoint [0,0,0] m,
//          integral_method covariance|average_3d_gradient|average_depth_change,
//          smoothing_size_px 10, max_depth_change_factor 0.02
// Example:
//   - id: normals
//     type: cloud.normals
//     params: {method: radius, radius_m: 0.05}
//     inputs: {cloud: voxel.cloud, sensor_pose: input.T_base_sensor}
#include <pcl/common/transforms.h>
#include <pcl/features/integral_image_normal.h>
#include <pcl/features/normal_3d.h>
#include <pcl/search/kdtree.h>

#include <limits>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to estimate normals for"};
constexpr graph::Input<Pose> kSensorPose{"sensor_pose", "optional T_base_sensor: the viewpoint"};
constexpr graph::Output<CloudXYZINormal> kOut{"cloud", "points with unit normals and curvature"};

constexpr const char* kExample = R"(- id: normals
  type: cloud.normals
  params: {method: radius, radius_m: 0.05}
  inputs: {cloud: voxel.cloud, sensor_pose: input.T_base_sensor}
)";

using pcl::PointXYZ;
using Normals = pcl::PointCloud<pcl::Normal>;

class NormalsNode final : public graph::Node {
 public:
  explicit NormalsNode(const graph::Params& params)
      : method_(params.get_string("method")),
        radius_m_(params.get_double("radius_m")),
        k_(static_cast<int>(params.get_int("k"))),
        integral_method_(params.get_string("integral_method")),
        smoothing_size_px_(params.get_double("smoothing_size_px")),
        max_depth_change_factor_(params.get_double("max_depth_change_factor")) {
    const auto& v = params.get_list("viewpoint");
    viewpoint_ = Eigen::Vector3d(v[0], v[1], v[2]);
  }

  void process(graph::ProcessContext& ctx) override {
    const auto pose = ctx.get(kSensorPose);
    ctx.set(kOut, visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
              return std::shared_ptr<const CloudXYZINormal>(estimate(cloud, pose.get()));
            }));
  }

 private:
  template <class PointT>
  std::shared_ptr<CloudXYZINormal> estimate(const pcl::PointCloud<PointT>& cloud,
                                            const Pose* pose) const {
    auto out = std::make_shared<CloudXYZINormal>();
    out->header = cloud.header;
    out->resize(cloud.size());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      pcl::PointXYZINormal& p = (*out)[i];
      p.x = cloud[i].x;
      p.y = cloud[i].y;
      p.z = cloud[i].z;
      if constexpr (requires { cloud[i].intensity; })
        p.intensity = cloud[i].intensity;
      else
        p.intensity = 0;
      p.normal_x = p.normal_y = p.normal_z = p.curvature = nan;
    }
    out->width = cloud.width;
    out->height = cloud.height;
    out->is_dense = false;
    const std::vector<int> finite = finite_indices(cloud);
    if (finite.empty()) return out;
    const Eigen::Vector3d viewpoint = pose ? pose->T.translation() : viewpoint_;
    const auto xyz = xyz_copy(cloud);
    if (method_ == "integral_image") {
      integral_image(*xyz, pose, *out);
    } else {
      Normals normals;
      pcl::NormalEstimation<PointXYZ, pcl::Normal> estimator;
      estimator.setInputCloud(xyz);
      estimator.setIndices(std::make_shared<pcl::Indices>(finite.begin(), finite.end()));
      estimator.setSearchMethod(std::make_shared<pcl::search::KdTree<PointXYZ>>());
      if (method_ == "knn")
        estimator.setKSearch(k_);
      else
        estimator.setRadiusSearch(radius_m_);
      estimator.setViewPoint(static_cast<float>(viewpoint.x()), static_cast<float>(viewpoint.y()),
                             static_cast<float>(viewpoint.z()));
      estimator.compute(normals);
      for (std::size_t k = 0; k < finite.size() && k < normals.size(); ++k)
        copy_normal(normals[k], (*out)[static_cast<std::size_t>(finite[k])]);
    }
    return out;
  }

  void integral_image(const CloudXYZ& xyz, const Pose* pose, CloudXYZINormal& out) const {
    if (xyz.height < 2)
      throw graph::NodeError(
          "method integral_image needs an organised cloud (width x height), got an unorganised "
          "one: use method radius or knn, or feed the organised cloud before any crop or voxel");
    // Integral images take z as depth: estimate in the sensor frame.
    auto sensor = std::make_shared<CloudXYZ>();
    const Eigen::Isometry3d T_base_sensor = pose ? pose->T : Eigen::Isometry3d::Identity();
    if (pose)
      pcl::transformPointCloud(xyz, *sensor, Eigen::Affine3d(T_base_sensor.inverse().matrix()),
                               true);
    else
      *sensor = xyz;
    pcl::IntegralImageNormalEstimation<PointXYZ, pcl::Normal> estimator;
    using Estimator = pcl::IntegralImageNormalEstimation<PointXYZ, pcl::Normal>;
    estimator.setNormalEstimationMethod(
        integral_method_ == "average_3d_gradient"    ? Estimator::AVERAGE_3D_GRADIENT
        : integral_method_ == "average_depth_change" ? Estimator::AVERAGE_DEPTH_CHANGE
                                                     : Estimator::COVARIANCE_MATRIX);
    estimator.setNormalSmoothingSize(static_cast<float>(smoothing_size_px_));
    estimator.setMaxDepthChangeFactor(static_cast<float>(max_depth_change_factor_));
    const Eigen::Vector3d viewpoint = pose ? Eigen::Vector3d::Zero() : viewpoint_;  // sensor frame
    estimator.setViewPoint(static_cast<float>(viewpoint.x()), static_cast<float>(viewpoint.y()),
                           static_cast<float>(viewpoint.z()));
    estimator.setInputCloud(sensor);
    Normals normals;
    estimator.compute(normals);
    const Eigen::Matrix3f R = T_base_sensor.linear().cast<float>();
    for (std::size_t i = 0; i < normals.size() && i < out.size(); ++i) {
      if (!is_finite_point(out[i])) continue;
      pcl::Normal n = normals[i];
      n.getNormalVector3fMap() = R * n.getNormalVector3fMap();
      copy_normal(n, out[i]);
    }
  }

  static void copy_normal(const pcl::Normal& n, pcl::PointXYZINormal& p) {
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z))
      return;
    p.normal_x = n.normal_x;
    p.normal_y = n.normal_y;
    p.normal_z = n.normal_z;
    p.curvature = n.curvature;
  }

  std::string method_;
  double radius_m_;
  int k_;
  std::string integral_method_;
  double smoothing_size_px_;
  double max_depth_change_factor_;
  Eigen::Vector3d viewpoint_;
};

}  // namespace

graph::NodeSpec normals_spec() {
  return graph::SpecBuilder(
             "cloud.normals",
             "Estimates point normals and curvature (radius, k nearest or integral image).")
      .input(kIn)
      .input(kSensorPose, /*optional=*/true)
      .output(kOut)
      .param_enum("method", "radius", {"radius", "knn", "integral_image"},
                  "neighbourhood: fixed radius, k nearest, or integral images (organised clouds)")
      .param_double("radius_m", 0.05, "m", 1e-4, 10.0, "neighbourhood radius (method radius)")
      .param_int("k", 20, "points", 3, 10000, "neighbours (method knn)")
      .param_list("viewpoint", std::vector<double>{0, 0, 0}, 3, "m",
                  "normals face this point when sensor_pose is not connected")
      .param_enum("integral_method", "covariance",
                  {"covariance", "average_3d_gradient", "average_depth_change"},
                  "integral-image estimator (method integral_image)")
      .param_double("smoothing_size_px", 10.0, "px", 1.0, 100.0,
                    "integral-image smoothing window (method integral_image)")
      .param_double("max_depth_change_factor", 0.02, "", 1e-4, 10.0,
                    "depth step that ends a smoothing window, relative to depth (integral_image)")
      .example(kExample)
      .make<NormalsNode>();
}

}  // namespace lintel::cloud
