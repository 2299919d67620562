// Projects every point orthogonally onto a plane: p' = p - (n.p + d) n, with n normalised,
// e.g. door-leaf inliers onto their fitted plane before cloud.hull measures the leaf (laser
// paper, Rusu et al., section IV: "the inliers of the models found are then projected onto
// their respective planes" before the bounding polygons are estimated). The plane is
// planes[plane_index] when `planes` is connected (no such plane: empty output), else the
// `coefficients` parameter. Other fields (intensity, colour, normals) are copied. NaN
// points are dropped; the output is unorganised.
// Inputs:  cloud    Cloud    any point type
//          planes   Planes   optional: plane to project onto (cloud.fit_plane)
// Outputs: cloud    Cloud    same point type, projected points
// Params:  coefficients [0,0,1,0] (a, b, c, d of ax + by + cz + d = 0), plane_index 0
// Example:
//   - id: on_leaf
//     type: cloud.project_plane
//     inputs: {cloud: leaf.inliers, planes: leaf.planes}
#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "points to project"};
constexpr graph::Input<Planes> kPlanes{"planes", "optional: the plane to project onto"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "projected points (same point type)"};

constexpr const char* kExample = R"(- id: on_leaf
  type: cloud.project_plane
  inputs: {cloud: leaf.inliers, planes: leaf.planes}
)";

class ProjectPlane final : public graph::Node {
 public:
  explicit ProjectPlane(const graph::Params& params)
      : plane_index_(static_cast<std::size_t>(params.get_int("plane_index"))) {
    const auto& c = params.get_list("coefficients");
    coefficients_ = Eigen::Vector4d(c[0], c[1], c[2], c[3]);
    if (coefficients_.head<3>().norm() < 1e-9)
      throw graph::NodeError(
          "coefficients [a, b, c, d] need a non-zero normal (a, b, c), e.g. [0, 0, 1, 0]");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto planes = ctx.get(kPlanes);
    Eigen::Vector4d plane = coefficients_;
    bool have_plane = true;
    if (planes) {
      have_plane = plane_index_ < planes->size();
      if (have_plane) plane = (*planes)[plane_index_].coefficients;
    }
    ctx.set_packet(kOut.name, visit_cloud_or_normals(*ctx.packet(kIn.name), [&](const auto& cloud) {
                     auto out = empty_like(cloud);
                     if (!have_plane || !plane.allFinite()) return cloud_packet(out);
                     const double scale = plane.head<3>().norm();
                     if (scale < 1e-12) return cloud_packet(out);
                     const Eigen::Vector3d n = plane.head<3>() / scale;
                     const double d = plane[3] / scale;
                     out->reserve(cloud.size());
                     for (const auto& p : cloud) {
                       if (!is_finite_point(p)) continue;
                       auto q = p;
                       const Eigen::Vector3d x = p.getVector3fMap().template cast<double>();
                       q.getVector3fMap() = (x - (n.dot(x) + d) * n).template cast<float>();
                       out->push_back(q);
                     }
                     return cloud_packet(out);
                   }));
  }

 private:
  Eigen::Vector4d coefficients_;
  std::size_t plane_index_;
};

}  // namespace

graph::NodeSpec project_plane_spec() {
  return graph::SpecBuilder("cloud.project_plane", "Projects points orthogonally onto a plane.")
      .input(kIn)
      .input(kPlanes, /*optional=*/true)
      .output(kOut, std::string(kIn.name))
      .param_list("coefficients", std::vector<double>{0, 0, 1, 0}, 4, "",
                  "plane a x + b y + c z + d = 0 (d in m) when `planes` is not connected")
      .param_int("plane_index", 0, "", 0, 100000, "which plane of `planes` to use")
      .example(kExample)
      .make<ProjectPlane>();
}

}  // namespace lintel::cloud
