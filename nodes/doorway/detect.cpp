// Open doorways in a cloud in the base frame (wheelchair paper, Derry & Argall, section III,
// Algorithm 1): vertical walls are fitted one after another by RANSAC and removed; each wall's
// stripe at stripe_height_m is scanned for gaps of width [min_width_m, max_width_m]; a gap is a
// doorway when the rectangle above it up to door_height_m holds (almost) no wall points, the
// extended volume behind it holds no partly open leaf, and nothing stands between the sensor
// and it. Works on organised and unorganised clouds; walls are fitted on a subsample (every
// fit_stride-th row and column), the stripe and the volumes use every point. The steps and
// their departures from the paper are in doorway_detector.hpp, wall_fit.cpp, stripe_gaps.cpp
// and opening.cpp. Paper values where ours differ: alpha 0.4 (a glass wall leaves only its
// frame, found after the room behind it), door_height_m 2.13 (above the 2.03-2.05 m head of
// common doorways, whose casing would then fill the rectangle), min_stripe_points 1; the
// paper does not give its RANSAC distance. docs/doorway.md has the evaluation.
// Inputs:  cloud          Cloud     points in the base frame (z up, floor at z = 0)
//          T_base_sensor  Pose      sensor pose (optional): doorway normals face it and the
//                                   line-of-sight test starts there; base origin when absent
// Outputs: doorways       Doorways  centre on the floor, horizontal normal towards the sensor,
//                                   clear width, score 1/(1 + points tolerated in the opening)
// Params:  stripe_height_m 1.0, delta_m 0.02, min_stripe_points 5, door_height_m 1.95,
//          min_height_m 0.1, min_width_m 0.82, max_width_m 1.64, alpha 0.05,
//          wall_distance_m 0.04, removal_distance_m 0.1, max_walls 8, min_wall_points 150,
//          ransac_iterations 200, fit_stride 4, max_opening_points 10, clearance_depth_m 0.3,
//          side_margin_m 0.1, check_line_of_sight true, end_gaps true, seed 1
// Example:
//   - id: doorways
//     type: doorway.detect
//     params: {min_width_m: 0.82, max_width_m: 1.64, stripe_height_m: 1.0}
//     inputs: {cloud: to_base.cloud, T_base_sensor: input.T_base_sensor}
#include <string>

#include "nodes/cloud/dispatch.hpp"
#include "nodes/common/results.hpp"
#include "nodes/doorway/cloud_points.hpp"
#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {
namespace {

constexpr graph::Input<AnyCloud> kCloud{"cloud", "points in the base frame (z up, floor z = 0)"};
constexpr graph::Input<Pose> kSensor{"T_base_sensor",
                                     "sensor pose; the base origin is used when unconnected"};
constexpr graph::Output<Doorways> kDoorways{"doorways", "open doorways found in the frame"};

constexpr const char* kExample = R"(- id: doorways
  type: doorway.detect
  params: {min_width_m: 0.82, max_width_m: 1.64, stripe_height_m: 1.0}
  inputs: {cloud: to_base.cloud, T_base_sensor: input.T_base_sensor}
)";

DoorwayParams read_params(const graph::Params& p) {
  DoorwayParams out;
  out.stripe_height_m = p.get_double("stripe_height_m");
  out.delta_m = p.get_double("delta_m");
  out.min_stripe_points = static_cast<int>(p.get_int("min_stripe_points"));
  out.door_height_m = p.get_double("door_height_m");
  out.min_height_m = p.get_double("min_height_m");
  out.min_width_m = p.get_double("min_width_m");
  out.max_width_m = p.get_double("max_width_m");
  out.alpha = p.get_double("alpha");
  out.wall_distance_m = p.get_double("wall_distance_m");
  out.removal_distance_m = p.get_double("removal_distance_m");
  out.max_walls = static_cast<int>(p.get_int("max_walls"));
  out.min_wall_points = static_cast<int>(p.get_int("min_wall_points"));
  out.ransac_iterations = static_cast<int>(p.get_int("ransac_iterations"));
  out.max_opening_points = static_cast<int>(p.get_int("max_opening_points"));
  out.clearance_depth_m = p.get_double("clearance_depth_m");
  out.side_margin_m = p.get_double("side_margin_m");
  out.check_line_of_sight = p.get_bool("check_line_of_sight");
  out.end_gaps = p.get_bool("end_gaps");
  out.seed = static_cast<std::uint32_t>(p.get_int("seed"));
  auto require = [](bool ok, const char* what) {
    if (!ok) throw graph::NodeError(what);
  };
  require(out.min_width_m < out.max_width_m,
          "min_width_m must be below max_width_m; set the doorway width range [min, max]");
  require(out.min_height_m + out.delta_m < out.stripe_height_m &&
              out.stripe_height_m + out.delta_m < out.door_height_m,
          "need min_height_m < stripe_height_m - delta_m and stripe_height_m + delta_m < "
          "door_height_m: the stripe must lie inside the checked opening");
  require(2 * out.side_margin_m < out.min_width_m,
          "side_margin_m must be below half of min_width_m, or no opening keeps an inner part");
  return out;
}

class Detect final : public graph::Node {
 public:
  explicit Detect(const graph::Params& params)
      : params_(read_params(params)), fit_stride_(static_cast<int>(params.get_int("fit_stride"))) {}

  void process(graph::ProcessContext& ctx) override {
    const auto sensor = ctx.get(kSensor);
    const Eigen::Vector2d viewpoint =
        sensor ? Eigen::Vector2d(sensor->T.translation().head<2>()) : Eigen::Vector2d::Zero();
    const DetectionPoints input = cloud::visit_cloud(*ctx.packet(kCloud.name), [&](const auto& c) {
      return collect_points(c, params_.min_height_m, fit_stride_);
    });
    ctx.emplace(kDoorways, detect_doorways(input.points, input.fit_points, viewpoint, params_));
  }

 private:
  DoorwayParams params_;
  int fit_stride_;
};

}  // namespace

graph::NodeSpec detect_spec() {
  const DoorwayParams d;
  return graph::SpecBuilder(
             "doorway.detect",
             "Open doorways: wall-stripe gaps with an empty opening (Derry & Argall).")
      .input(kCloud)
      .input(kSensor, /*optional=*/true)
      .output(kDoorways)
      .param_double("stripe_height_m", d.stripe_height_m, "m", 0.1, 3.0,
                    "h_s: height of the wall stripe scanned for gaps")
      .param_double("delta_m", d.delta_m, "m", 0.001, 0.5,
                    "δ: sphere radius of the gap scan and half height of the stripe")
      .param_int("min_stripe_points", d.min_stripe_points, "points", 1, 1000,
                 "a δ-sphere holding fewer stripe points counts as empty (paper 1). A Kinect "
                 "wall at 4.2 m, 60° off its normal, puts ~10 points in a 2 cm sphere; 5 ignores "
                 "the few noise points scattered into an opening. Use 1 for sparse clouds")
      .param_double("door_height_m", d.door_height_m, "m", 0.5, 4.0,
                    "h_d: the opening must be empty up to this height (paper 2.13)")
      .param_double("min_height_m", d.min_height_m, "m", 0.0, 1.0,
                    "points below (the floor) are ignored; the opening is checked from here")
      .param_double("min_width_m", d.min_width_m, "m", 0.1, 5.0,
                    "τ_wmin: narrowest clear width accepted (paper 0.82, ADA)")
      .param_double("max_width_m", d.max_width_m, "m", 0.1, 10.0,
                    "τ_wmax: widest clear width accepted (paper 1.64)")
      .param_double("alpha", d.alpha, "", 0.0, 1.0,
                    "α: stop fitting walls when fewer than α·|P| fit points remain (paper 0.4)")
      .param_double("wall_distance_m", d.wall_distance_m, "m", 0.001, 0.5,
                    "half width of the wall band: RANSAC inlier distance and wall membership")
      .param_double("removal_distance_m", d.removal_distance_m, "m", 0.0, 1.0,
                    "fit points this close to a found wall are removed with it (noisy far walls "
                    "go in one piece); at least wall_distance_m")
      .param_int("max_walls", d.max_walls, "walls", 1, 100, "walls fitted per frame at most")
      .param_int("min_wall_points", d.min_wall_points, "points", 2, 1'000'000,
                 "fit-subsample points a wall needs")
      .param_int("ransac_iterations", d.ransac_iterations, "", 1, 100'000,
                 "2-point vertical-plane hypotheses per wall")
      .param_int("fit_stride", 4, "px", 1, 64,
                 "walls are fitted on every fit_stride-th row and column (stride² points when "
                 "unorganised)")
      .param_int("max_opening_points", d.max_opening_points, "points", 0, 1'000'000,
                 "points tolerated in each checked volume of an opening (sensor noise)")
      .param_double("clearance_depth_m", d.clearance_depth_m, "m", 0.0, 3.0,
                    "extended volume behind the wall that must be empty (rejects partly open "
                    "doors, paper end of section III); 0 switches it off")
      .param_double("side_margin_m", d.side_margin_m, "m", 0.0, 1.0,
                    "the extended volume and line-of-sight wedge stay this far inside the jambs")
      .param_bool("check_line_of_sight", d.check_line_of_sight,
                  "reject gaps with points between the sensor and the opening (shadows)")
      .param_bool("end_gaps", d.end_gaps,
                  "also accept a gap at an end of the stripe whose far jamb is seen only at other "
                  "heights (it leaves the view at stripe height)")
      .param_int("seed", d.seed, "", 0, 4'294'967'295.0, "RANSAC seed")
      .example(kExample)
      .make<Detect>();
}

}  // namespace lintel::doorway
