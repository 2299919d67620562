// Finds the door handle inside each door candidate by colour (DRC poster, section D): the
// mean μ and standard deviation σ of the door region, a connected-component growth of the
// door surface from the pixels within μ ± k·σ, then, on the latch side only (the hinge side
// and the door's centre excluded), the first component that is not door surface counting
// from the bottom is the handle. Its 3D position is the median of the stereo points on it.
// Departures from the poster:
//  - the surface is grown from the pixels within μ ± k·σ per colour channel (k = sigma_k,
//    default 1 as in the poster) and then closed, so texture speckle does not count as
//    "not door"; σ is floored at min_sigma so a flat door still has a band;
//  - the search region is a band of the door's image height (band_bottom/top_frac, default
//    0.3-0.7 of the height: the ADA 0.86-1.22 m handle heights on a 2.03 m door) and of its
//    width from the latch edge (latch_inner_frac 0.4: the centre stays excluded), instead of
//    "the left or right hand side"; components touching the band's door edge are frame or
//    shadow and are skipped, and the component must be a handle-sized blob (area limits as
//    fractions of the door region);
//  - with hinge_side unknown both sides are searched and the larger, more compact blob wins;
//  - the 3D position is the camera ray through the blob's box centre (for a lever, its middle
//    between rose and tip) at the median stereo depth of the blob's pixels lying 1-12 cm in
//    front of the leaf; where the handle has no such points (a thin lever is often
//    unmatched), the ray is cut with the door's plane, which puts it on the leaf's face.
// Inputs:  image Image (left image, BGR or grey); candidates DoorCandidates2D; doors Doors
//          (optional, index-aligned with candidates: their handles get filled); disparity
//          Disparity (optional, points in the left optical frame); stereo StereoCamera or
//          camera Camera (optional, for 3D)
// Outputs: doors Doors (the input doors with `handle` set where one was found), handles
//          Handles (3D, base frame; empty without 3D), boxes Boxes (class handle)
// Params:  hinge_side unknown, sigma_k 1, min_sigma 6, band_bottom_frac 0.3, band_top_frac 0.7,
//          latch_inner_frac 0.4, edge_margin_frac 0.03, min_area_frac 0.0005,
//          max_area_frac 0.03
// Example:
//   - id: handle
//     type: image.handle_grow
//     params: {hinge_side: unknown}
//     inputs: {image: input.left, candidates: vote.candidates, doors: vote.doors,
//              disparity: disparity.disparity, stereo: input.stereo}
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/image/handle_region.hpp"

namespace lintel::image {
namespace {

constexpr graph::Input<Image> kImage{"image", "the image the candidates were found in"};
constexpr graph::Input<DoorCandidates2D> kCandidates{"candidates", "door line pairs"};
constexpr graph::Input<Doors> kDoorsIn{"doors", "3D doors, index-aligned with candidates"};
constexpr graph::Input<Disparity> kDisparity{"disparity", "stereo points of the left image"};
constexpr graph::Input<StereoCamera> kStereo{"stereo", "rig whose left camera took the image"};
constexpr graph::Input<Camera> kCamera{"camera", "camera that took the image"};
constexpr graph::Output<Doors> kDoorsOut{"doors", "the doors with their handles"};
constexpr graph::Output<Handles> kHandles{"handles", "handles in 3D (base frame)"};
constexpr graph::Output<Boxes> kBoxes{"boxes", "handle boxes in the image"};

constexpr const char* kExample = R"(- id: handle
  type: image.handle_grow
  params: {hinge_side: unknown}
  inputs: {image: input.left, candidates: vote.candidates, doors: vote.doors,
           disparity: disparity.disparity, stereo: input.stereo}
)";

class HandleGrow final : public graph::Node {
 public:
  explicit HandleGrow(const graph::Params& params) {
    options_.hinge_side = params.get_string("hinge_side");
    options_.sigma_k = params.get_double("sigma_k");
    options_.min_sigma = params.get_double("min_sigma");
    options_.band_bottom_frac = params.get_double("band_bottom_frac");
    options_.band_top_frac = params.get_double("band_top_frac");
    options_.latch_inner_frac = params.get_double("latch_inner_frac");
    options_.edge_margin_frac = params.get_double("edge_margin_frac");
    options_.min_area_frac = params.get_double("min_area_frac");
    options_.max_area_frac = params.get_double("max_area_frac");
    if (options_.band_bottom_frac >= options_.band_top_frac)
      throw graph::NodeError("band_bottom_frac must be below band_top_frac");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto image = ctx.get(kImage);
    const auto candidates = ctx.get(kCandidates);
    if (!image || image->mat.empty()) throw graph::NodeError("the image is empty");
    const auto doors_in = ctx.get(kDoorsIn);
    if (doors_in && doors_in->size() != candidates->size())
      throw graph::NodeError("doors (" + std::to_string(doors_in->size()) + ") and candidates (" +
                             std::to_string(candidates->size()) + ") are not index-aligned");
    std::optional<Camera> camera;
    if (const auto c = ctx.get(kCamera); c && c->known) camera = *c;
    if (const auto s = ctx.get(kStereo)) camera = s->left;
    const auto disparity = ctx.get(kDisparity);
    if (disparity && !disparity->points.empty() && disparity->points.size() != image->mat.size())
      throw graph::NodeError("disparity points are not the image's size");

    Doors doors = doors_in ? *doors_in : Doors{};
    Handles handles;
    Boxes boxes;
    for (std::size_t i = 0; i < candidates->size(); ++i) {
      const std::optional<HandleBlob> blob =
          find_handle_blob(image->mat, (*candidates)[i], options_);
      if (!blob) continue;
      boxes.push_back(Box{"handle", static_cast<double>(blob->box.x),
                          static_cast<double>(blob->box.y),
                          static_cast<double>(blob->box.x + blob->box.width),
                          static_cast<double>(blob->box.y + blob->box.height), blob->score});
      if (!camera) continue;
      const Door* door = doors_in ? &(*doors_in)[i] : nullptr;
      const std::optional<Eigen::Vector3d> position =
          handle_position(*blob, disparity ? disparity->points : cv::Mat(), *camera, door);
      if (!position) continue;
      Handle handle;
      handle.position = *position;
      handle.axis = handle_axis(*blob, door);
      handle.score = blob->score;
      handle.cue = "colour";
      handle.points = blob->area;
      handles.push_back(handle);
      if (door) doors[i].handle = handle;
    }
    ctx.emplace(kDoorsOut, std::move(doors));
    ctx.emplace(kHandles, std::move(handles));
    ctx.emplace(kBoxes, std::move(boxes));
  }

 private:
  HandleOptions options_;
};

}  // namespace

graph::NodeSpec handle_grow_spec() {
  return graph::SpecBuilder("image.handle_grow",
                            "Finds each door candidate's handle by connected-component colour "
                            "growth on the latch side, in 3D from stereo points (DRC poster D).")
      .input(kImage)
      .input(kCandidates)
      .input(kDoorsIn, /*optional=*/true)
      .input(kDisparity, /*optional=*/true)
      .input(kStereo, /*optional=*/true)
      .input(kCamera, /*optional=*/true)
      .output(kDoorsOut)
      .output(kHandles)
      .output(kBoxes)
      .param_enum("hinge_side", "unknown", {"left", "right", "unknown"},
                  "hinge side as seen in the image; the handle is searched on the other side "
                  "(unknown: both)")
      .param_double("sigma_k", 1.0, "", 0.1, 10.0,
                    "door surface = pixels within mean ± sigma_k·σ of the door region (poster: 1)")
      .param_double("min_sigma", 6.0, "grey levels", 0.0, 128.0,
                    "floor on σ so a flat-coloured door still has a tolerance band")
      .param_double("band_bottom_frac", 0.3, "", 0.0, 1.0,
                    "lowest handle position, as a fraction of the door's image height from "
                    "its bottom (ADA 0.86 m of a 2.03 m door = 0.42; margin for perspective)")
      .param_double("band_top_frac", 0.7, "", 0.0, 1.0,
                    "highest handle position, fraction of the door's height from the bottom")
      .param_double("latch_inner_frac", 0.4, "", 0.05, 0.5,
                    "searched width from the latch edge, fraction of the door width (the "
                    "centre beyond is excluded)")
      .param_double("edge_margin_frac", 0.03, "", 0.0, 0.2,
                    "strip along the door edges left out (frame, shadow), fraction of width")
      .param_double("min_area_frac", 0.0005, "", 0.0, 0.1,
                    "smallest handle blob, fraction of the door region's area")
      .param_double("max_area_frac", 0.03, "", 0.0, 0.5,
                    "largest handle blob, fraction of the door region's area")
      .example(kExample)
      .make<HandleGrow>();
}

}  // namespace lintel::image
