// Handle of each door candidate from the full-resolution scan (Rusu et al. 2009, section V,
// Algorithm 2): P_s near the door plane, inside its bounds and in the ADA height band;
// curvature (eq. 2) and intensity, each cut by the Chebyshev alpha sweep to alpha_max at the
// alpha nearest the trimean of the outside-counts; P_f = P_c n P_h (eq. 3); clusters; the best
// horizontal line along the door axis. Departure: without intensity (XYZ clouds, or a channel
// that is constant) the plane offset replaces it, and the handle says so: cue "intensity" or
// "geometry" (also score >= 0.5 resp. < 0.5; docs/laser.md). Steps:
// nodes/laser/handle_detection.hpp.
// Inputs:  cloud    Cloud    full-resolution scan, base frame (XYZI for intensity; merge
//                            several scans of a static scene with laser.merge_scans)
//          doors    Doors    door candidates (laser.doors)
// Outputs: doors    Doors    the same doors, `handle` filled where one was found
//          handles  Handles  every handle found, in door order
// Params:  h_d_m 0.1, band_m [0.75, 1.3], edge_margin_m 0.03, curvature_radius_m 0.1,
//          alpha_max 7, alpha_step 0.1, cluster_tolerance_m 0.04, min_handle_points 5,
//          line_tolerance_m 0.015, min_standoff_m 0.025
// Example:
//   - id: handles
//     type: laser.handles
//     params: {h_d_m: 0.1, band_m: [0.75, 1.3], min_handle_points: 5}
//     inputs: {cloud: crop.cloud, doors: doors.doors}
#include "graph/node.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/laser/handle_detection.hpp"

namespace lintel::laser {
namespace {

constexpr graph::Input<AnyCloud> kCloud{"cloud", "full-resolution scan in the base frame"};
constexpr graph::Input<Doors> kDoorsIn{"doors", "door candidates"};
constexpr graph::Output<Doors> kDoorsOut{"doors", "the doors with their handle filled"};
constexpr graph::Output<Handles> kHandles{"handles", "all handles found"};

constexpr const char* kExample = R"(- id: handles
  type: laser.handles
  params: {h_d_m: 0.1, band_m: [0.75, 1.3], min_handle_points: 5}
  inputs: {cloud: crop.cloud, doors: doors.doors}
)";

class LaserHandles final : public graph::Node {
 public:
  explicit LaserHandles(const graph::Params& p) {
    params_.h_d = p.get_double("h_d_m");
    const auto band = p.get_list("band_m");
    params_.min_z = band[0];
    params_.max_z = band[1];
    params_.edge_margin_m = p.get_double("edge_margin_m");
    params_.curvature_radius_m = p.get_double("curvature_radius_m");
    params_.alpha_max = p.get_double("alpha_max");
    params_.alpha_step = p.get_double("alpha_step");
    params_.cluster_tolerance_m = p.get_double("cluster_tolerance_m");
    params_.min_handle_points = static_cast<int>(p.get_int("min_handle_points"));
    params_.line_tolerance_m = p.get_double("line_tolerance_m");
    params_.min_standoff_m = p.get_double("min_standoff_m");
    if (params_.min_z >= params_.max_z)
      throw graph::NodeError("band_m must be [low, high] with low < high, e.g. [0.75, 1.3]");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto doors_in = ctx.get(kDoorsIn);
    const graph::Packet* packet = ctx.packet(kCloud.name);
    if (packet == nullptr || doors_in == nullptr)
      throw graph::NodeError("inputs 'cloud' and 'doors' are both required; connect them");
    Doors doors = *doors_in;
    Handles handles;
    if (!doors.empty()) {
      const Scan scan = scan_from_packet(*packet, Eigen::Vector3f::Zero());
      for (Door& door : doors) {
        door.handle.reset();
        if (const auto found = detect_handle(scan, door, params_)) {
          door.handle = found->handle;
          handles.push_back(found->handle);
        }
      }
    }
    ctx.emplace(kDoorsOut, std::move(doors));
    ctx.emplace(kHandles, std::move(handles));
  }

 private:
  HandleParams params_;
};

}  // namespace

graph::NodeSpec handles_spec() {
  const HandleParams d;
  return graph::SpecBuilder("laser.handles",
                            "Door handles from curvature and intensity (Rusu et al. 2009, V).")
      .input(kCloud)
      .input(kDoorsIn)
      .output(kDoorsOut)
      .output(kHandles)
      .param_double("h_d_m", d.h_d, "m", 0.01, 0.5,
                    "h_d: maximum distance of a handle from its door plane")
      .param_list("band_m", std::vector<double>{d.min_z, d.max_z}, 2, "m",
                  "[low, high] handle height band (ADA 0.86-1.22 m plus margin)", 0.0, 3.0)
      .param_double("edge_margin_m", d.edge_margin_m, "m", 0, 0.3,
                    "the leaf's outer margin (casing, gap) is not searched")
      .param_double("curvature_radius_m", d.curvature_radius_m, "m", 0.005, 0.3,
                    "neighbourhood radius of the curvature of eq. (2)")
      .param_double("alpha_max", d.alpha_max, "sigma", 1, 20,
                    "largest Chebyshev alpha (7: at least 98% of values inside)")
      .param_double("alpha_step", d.alpha_step, "sigma", 0.01, 1, "step of the alpha sweep")
      .param_double("cluster_tolerance_m", d.cluster_tolerance_m, "m", 0.005, 0.5,
                    "Euclidean clustering distance of the handle candidates P_f")
      .param_int("min_handle_points", d.min_handle_points, "points", 2, 100000,
                 "fewest line inliers for a handle (the paper rejects 3 hits)")
      .param_double("line_tolerance_m", d.line_tolerance_m, "m", 0.001, 0.2,
                    "vertical inlier distance of the horizontal handle line")
      .param_double("min_standoff_m", d.min_standoff_m, "m", 0, 0.3,
                    "a handle's mean distance from the leaf plane is at least this")
      .example(kExample)
      .make<LaserHandles>();
}

}  // namespace lintel::laser
