// Keeps the points whose normal is perpendicular to an axis (vertical surfaces such as walls
// and door leaves, for axis z) or parallel to it (horizontal surfaces: floor, handles' tops),
// within max_angle_deg. Normals are treated as unoriented (n and -n count the same). Follows
// the laser paper (Rusu et al., section IV, Algorithm 1 line 3: keep the points with
// n_i . Z ~ 0); departs from it only in offering the parallel mode and any axis.
// Points with NaN coordinates or normals are dropped; the output is unorganised.
// Inputs:  cloud   CloudXYZINormal   points with normals (cloud.normals)
// Outputs: cloud   CloudXYZINormal   kept points
// Params:  axis [0,0,1], mode perpendicular|parallel, max_angle_deg 15
// Example:
//   - id: vertical
//     type: cloud.normal_filter
//     params: {axis: [0, 0, 1], mode: perpendicular, max_angle_deg: 15}
//     inputs: {cloud: normals.cloud}
#include "nodes/cloud/dispatch.hpp"

namespace lintel::cloud {
namespace {

constexpr graph::Input<CloudXYZINormal> kIn{"cloud", "points with normals"};
constexpr graph::Output<CloudXYZINormal> kOut{"cloud", "points whose normals pass"};

constexpr const char* kExample = R"(- id: vertical
  type: cloud.normal_filter
  params: {axis: [0, 0, 1], mode: perpendicular, max_angle_deg: 15}
  inputs: {cloud: normals.cloud}
)";

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

class NormalFilter final : public graph::Node {
 public:
  explicit NormalFilter(const graph::Params& params) {
    const auto& a = params.get_list("axis");
    axis_ = Eigen::Vector3f(static_cast<float>(a[0]), static_cast<float>(a[1]),
                            static_cast<float>(a[2]));
    if (axis_.norm() < 1e-9f)
      throw graph::NodeError("axis must not be [0, 0, 0]; give a direction such as [0, 0, 1]");
    axis_.normalize();
    const double max_angle = params.get_double("max_angle_deg") * kDegToRad;
    perpendicular_ = params.get_string("mode") == "perpendicular";
    // perpendicular: angle(n, plane normal to axis) <= max  <=>  |n.a| <= sin(max)
    // parallel:      angle(n, axis) <= max                  <=>  |n.a| >= cos(max)
    limit_ = static_cast<float>(perpendicular_ ? std::sin(max_angle) : std::cos(max_angle));
  }

  void process(graph::ProcessContext& ctx) override {
    const auto cloud = ctx.get(kIn);
    auto out = empty_like(*cloud);
    out->reserve(cloud->size());
    for (const auto& p : *cloud) {
      if (!is_finite_point(p)) continue;
      const Eigen::Vector3f n = p.getNormalVector3fMap();
      if (!n.allFinite() || n.squaredNorm() < 1e-12f) continue;
      const float c = std::abs(n.normalized().dot(axis_));
      if (perpendicular_ ? c <= limit_ : c >= limit_) out->push_back(p);
    }
    ctx.set(kOut, std::shared_ptr<const CloudXYZINormal>(std::move(out)));
  }

 private:
  Eigen::Vector3f axis_;
  bool perpendicular_ = true;
  float limit_ = 0;
};

}  // namespace

graph::NodeSpec normal_filter_spec() {
  return graph::SpecBuilder("cloud.normal_filter",
                            "Keeps points whose normal is perpendicular or parallel to an axis.")
      .input(kIn)
      .output(kOut)
      .param_list("axis", std::vector<double>{0, 0, 1}, 3, "", "reference axis")
      .param_enum("mode", "perpendicular", {"perpendicular", "parallel"},
                  "perpendicular: normal at right angles to the axis (vertical surfaces for z); "
                  "parallel: normal along the axis (horizontal surfaces for z)")
      .param_double("max_angle_deg", 15.0, "deg", 0.0, 90.0, "allowed deviation")
      .example(kExample)
      .make<NormalFilter>();
}

}  // namespace lintel::cloud
