// Computes the 2D boundary polygon of roughly planar points: convex (pcl::ConvexHull) or
// concave with alpha shapes (pcl::ConcaveHull, alpha_m = largest circumradius kept; smaller
// follows indentations more closely). PCL projects the points onto their PCA plane first.
// Follows the laser paper (Rusu et al., section IV: the plane inliers are projected onto
// their plane and "a set of bounding 2D polygonal structures is estimated"); departs from
// it in offering both hull types and returning one polygon. Area is the polygon's (Newell
// normal in the polygon's plane). NaN points are dropped; fewer than 3 finite points or
// collinear points give an empty polygon (qhull would fail on them). For a concave hull
// with several rings the largest is returned.
// Inputs:  cloud     Cloud     any point type, roughly planar (e.g. cloud.project_plane)
// Outputs: polygon   Polygon   boundary vertices in order, area
// Params:  type convex|concave, alpha_m 0.1
// Example:
//   - id: outline
//     type: cloud.hull
//     params: {type: concave, alpha_m: 0.1}
//     inputs: {cloud: on_leaf.cloud}
#include <pcl/surface/concave_hull.h>
#include <pcl/surface/convex_hull.h>

#include <Eigen/Eigenvalues>

#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "roughly planar points"};
constexpr graph::Output<Polygon> kOut{"polygon", "boundary polygon"};

constexpr const char* kExample = R"(- id: outline
  type: cloud.hull
  params: {type: concave, alpha_m: 0.1}
  inputs: {cloud: on_leaf.cloud}
)";

// Area of a closed planar polygon in 3D: half the norm of the Newell normal.
double polygon_area(const std::vector<Eigen::Vector3d>& v) {
  Eigen::Vector3d twice_area = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < v.size(); ++i) twice_area += v[i].cross(v[(i + 1) % v.size()]);
  return 0.5 * twice_area.norm();
}

// True when the points span a plane: the second PCA eigenvalue is not negligible.
bool spans_a_plane(const CloudXYZ& xyz) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : xyz) mean += p.getVector3fMap().cast<double>();
  mean /= static_cast<double>(xyz.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : xyz) {
    const Eigen::Vector3d d = p.getVector3fMap().cast<double>() - mean;
    covariance += d * d.transpose();
  }
  const Eigen::Vector3d eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvalues();
  return eigenvalues[1] > 1e-12 * std::max(1.0, eigenvalues[2]);  // ascending order
}

class Hull final : public graph::Node {
 public:
  explicit Hull(const graph::Params& params)
      : concave_(params.get_string("type") == "concave"), alpha_m_(params.get_double("alpha_m")) {}

  void process(graph::ProcessContext& ctx) override {
    const auto xyz = visit_cloud_or_normals(*ctx.packet(kIn.name), [](const auto& cloud) {
      return xyz_copy(*subset(cloud, finite_indices(cloud)));
    });
    ctx.emplace(kOut, hull(xyz));
  }

 private:
  Polygon hull(const CloudXYZ::Ptr& xyz) const {
    Polygon polygon;
    if (xyz->size() < 3 || !spans_a_plane(*xyz)) return polygon;
    CloudXYZ vertices;
    std::vector<pcl::Vertices> rings;
    if (concave_) {
      pcl::ConcaveHull<pcl::PointXYZ> hull;
      hull.setInputCloud(xyz);
      hull.setAlpha(alpha_m_);
      hull.setDimension(2);
      hull.reconstruct(vertices, rings);
    } else {
      pcl::ConvexHull<pcl::PointXYZ> hull;
      hull.setInputCloud(xyz);
      hull.setDimension(2);
      hull.reconstruct(vertices, rings);
    }
    for (const pcl::Vertices& ring : rings) {
      std::vector<Eigen::Vector3d> ring_vertices;
      for (auto index : ring.vertices) {
        if (static_cast<std::size_t>(index) >= vertices.size()) continue;
        ring_vertices.push_back(vertices[index].getVector3fMap().cast<double>());
      }
      const double area = polygon_area(ring_vertices);
      if (ring_vertices.size() >= 3 && area > polygon.area_m2) {
        polygon.vertices = std::move(ring_vertices);
        polygon.area_m2 = area;
      }
    }
    return polygon;
  }

  bool concave_;
  double alpha_m_;
};

}  // namespace

graph::NodeSpec hull_spec() {
  return graph::SpecBuilder("cloud.hull",
                            "Convex or concave (alpha-shape) 2D hull polygon of planar points.")
      .input(kIn)
      .output(kOut)
      .param_enum("type", "convex", {"convex", "concave"},
                  "convex hull or alpha-shape concave hull")
      .param_double("alpha_m", 0.1, "m", 1e-4, 100.0,
                    "concave: largest alpha-disc radius kept (smaller follows the boundary closer)")
      .example(kExample)
      .make<Hull>();
}

}  // namespace lintel::cloud
