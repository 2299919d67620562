// The handle's 3D position and orientation from a heat-map network (Mochurad et al.,
// door-handle-cnn-rgbd, "Proposed algorithm", "Postprocessing" and Algorithm 1
// DetectHandleWithNN): the network (any ONNX model with a 5-channel output, run by OpenCV DNN
// like detect.onnx) gives per pixel the probability of being the handle centre (channel 0) and
// an orientation quaternion (channels 1-4). Decoding: the peak of channel 0, refined to
// sub-pixel by a parabola through the log-probabilities of its neighbours; mapped from the
// heat map through the network input back to the image; depth d at the peak (below); the
// camera-frame point by eq. 1, x = (u - cx) d / fx,
// y = (v - cy) d / fy, z = d; then camera.T_base_camera into the base frame. The orientation is
// the probability-weighted mean quaternion around the peak (sign-aligned), rotated into the base
// frame; `axis` is the handle frame's x axis (the lever direction) under that rotation.
// Depth (`depth_from`): the paper reads the depth at the peak. `median` does that robustly (the
// median of the valid depths within depth_window_px). A peak a centimetre off a 2 cm lever bar
// then reads the leaf 5-8 cm behind it (the handle's standoff), which was most of the 3D error
// on simulated test scenes; so `front` (the default) takes the nearest surface around the peak
// instead: the front_quantile of the valid depths within handle_window_m (sized with the median
// depth), plus surface_offset_m, the grasp point lying inside the bar or knob, not on its skin.
// Departures: the paper gives neither the channel order of the quaternion (`quaternion_order`,
// default x y z w) nor its reference frame (taken as the camera optical frame), nor how the
// image is brought to 448 x 448 (`resize`, default stretch: the paper keeps the camera's
// intrinsics fixed between training and use) nor its output activation (`activation`). Several
// handles are found by suppressing each peak's region (the paper finds one). A peak without
// valid depth gives a box but no handle. `input_channels: rgbd` feeds the depth to the network
// too, as a 4th plane (learn/handle_net.py, lintel's own network, is trained that way).
// Inputs:  image   Image    8-bit BGR (grey accepted), what the network sees
//          depth   Depth    metres, registered to the image (same size)
//          camera  Camera   intrinsics (must be known) and T_base_camera
// Outputs: handles Handles  position (base frame, m), axis, orientation, side (of a lever's free
//                           end, seen from the camera), score = peak probability
//          boxes   Boxes    class "handle", the region of each peak in image pixels
// Params:  model (required), input_size [448, 448], resize stretch, pad_value 0, swap_rb true,
//          input_channels rgb, depth_max_m 8, layout auto, activation none, quaternion_order xyzw,
//          min_score 0.5, max_handles 1, region_fraction 0.5, depth_window_px 3, min_depth_pixels
//          3, orientation_window_px 1
// Example:
//   - id: handle_net
//     type: detect.handle_heatmap
//     params: {model: models/mobile_isometry_det.onnx, input_size: [448, 448], min_score: 0.5}
//     inputs: {image: input.image, depth: input.depth, camera: input.camera}
#include <algorithm>
#include <cmath>

#include "graph/node.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/detect/heatmap_decode.hpp"
#include "nodes/detect/onnx_model.hpp"

namespace lintel::detect {
namespace {

constexpr graph::Input<Image> kImage{"image", "colour image the network sees (8-bit BGR or grey)"};
constexpr graph::Input<Depth> kDepth{"depth", "depth in metres registered to the image"};
constexpr graph::Input<Camera> kCamera{"camera", "intrinsics of the image and T_base_camera"};
constexpr graph::Output<Handles> kHandles{"handles", "handles in the base frame with orientation"};
constexpr graph::Output<Boxes> kBoxes{"boxes", "class handle: each heat-map peak's region"};

constexpr const char* kExample = R"(- id: handle_net
  type: detect.handle_heatmap
  params: {model: models/mobile_isometry_det.onnx, input_size: [448, 448], min_score: 0.5}
  inputs: {image: input.image, depth: input.depth, camera: input.camera}
)";

Preprocess preprocess_from(const graph::Params& p) {
  const std::vector<double>& size = p.get_list("input_size");
  Preprocess pre;
  pre.width = static_cast<int>(size[0]);
  pre.height = static_cast<int>(size[1]);
  if (pre.width != size[0] || pre.height != size[1])
    throw graph::NodeError("input_size must be whole pixels");
  pre.resize = p.get_string("resize") == "letterbox" ? Resize::Letterbox : Resize::Stretch;
  pre.pad_value = p.get_double("pad_value");
  pre.swap_rb = p.get_bool("swap_rb");
  pre.depth_channels = p.get_string("input_channels") == "rgbd" ? 1 : 0;
  return pre;
}

class HandleHeatmap final : public graph::Node {
 public:
  explicit HandleHeatmap(const graph::Params& p)
      : pre_(preprocess_from(p)),
        model_(p.get_string("model"), pre_),
        sigmoid_(p.get_string("activation") == "sigmoid"),
        depth_max_m_(p.get_double("depth_max_m")),
        order_(p.get_string("quaternion_order") == "wxyz" ? QuaternionOrder::Wxyz
                                                          : QuaternionOrder::Xyzw),
        min_score_(p.get_double("min_score")),
        max_handles_(static_cast<int>(p.get_int("max_handles"))),
        region_fraction_(p.get_double("region_fraction")),
        depth_window_(static_cast<int>(p.get_int("depth_window_px"))),
        front_(p.get_string("depth_from") == "front"),
        handle_window_m_(p.get_double("handle_window_m")),
        front_quantile_(p.get_double("front_quantile")),
        surface_offset_m_(p.get_double("surface_offset_m")),
        min_depth_pixels_(static_cast<int>(p.get_int("min_depth_pixels"))),
        orientation_window_(static_cast<int>(p.get_int("orientation_window_px"))) {
    const std::vector<int>& shape = model_.output_shapes().front();
    const std::string& layout = p.get_string("layout");
    const std::optional<HeatmapLayout> found = detect_heatmap_layout(shape);
    const std::string where =
        "model '" + model_.file().string() + "': output shape " + shape_text(shape);
    if (!found)
      throw graph::NodeError(where +
                             " is not a 5-channel map [1, 5, H, W] or [1, H, W, 5] (channel 0 "
                             "centre probability, 1-4 orientation quaternion)");
    layout_ = layout == "nchw"   ? HeatmapLayout::Nchw
              : layout == "nhwc" ? HeatmapLayout::Nhwc
                                 : *found;
    if (layout != "auto" && layout_ != *found)
      throw graph::NodeError(where + " is not " +
                             (layout == "nchw" ? "[1, 5, H, W]" : "[1, H, W, 5]"));
  }

  void process(graph::ProcessContext& ctx) override {
    const auto image = ctx.get(kImage);
    const auto depth = ctx.get(kDepth);
    const auto camera = ctx.get(kCamera);
    if (!image || !depth || !camera)
      throw graph::NodeError("inputs image, depth and camera are required");
    if (!camera->known)
      throw graph::NodeError(
          "the camera has no intrinsics (a bare photo): the handle's 3D position "
          "needs fx, fy, cx, cy");
    const cv::Mat& z = depth->metres;
    if (z.type() != CV_32FC1) throw graph::NodeError("input 'depth' must be CV_32FC1 metres");
    if (z.size() != image->mat.size())
      throw graph::NodeError("depth is " + std::to_string(z.cols) + "x" + std::to_string(z.rows) +
                             " but the image " + std::to_string(image->mat.cols) + "x" +
                             std::to_string(image->mat.rows) +
                             ": register the depth to the colour image");
    if (camera->width > 0 &&
        (camera->width != image->mat.cols || camera->height != image->mat.rows))
      throw graph::NodeError("the camera's intrinsics are for " + std::to_string(camera->width) +
                             "x" + std::to_string(camera->height) + " images, the image is " +
                             std::to_string(image->mat.cols) + "x" +
                             std::to_string(image->mat.rows));

    InputMapping mapping;
    cv::Mat blob = make_blob(image->mat, pre_, mapping);
    if (pre_.depth_channels > 0) blob = add_depth_plane(blob, z, pre_, mapping, depth_max_m_);
    const std::vector<cv::Mat> outputs = model_.forward(blob);
    const Heatmap heatmap = split_heatmap(outputs.front(), layout_, sigmoid_);
    // Heat-map pixels -> network-input pixels (the decoder may put out a coarser map).
    const double to_net_x = static_cast<double>(pre_.width) / heatmap.probability.cols;
    const double to_net_y = static_cast<double>(pre_.height) / heatmap.probability.rows;
    const double w = image->mat.cols, h = image->mat.rows;

    Handles handles;
    Boxes boxes;
    for (const HeatmapPeak& peak :
         find_peaks(heatmap.probability, min_score_, max_handles_, region_fraction_)) {
      Box box;
      box.class_name = "handle";
      box.x0 = std::clamp(mapping.image_x(peak.x0 * to_net_x), 0.0, w);
      box.x1 = std::clamp(mapping.image_x(peak.x1 * to_net_x), 0.0, w);
      box.y0 = std::clamp(mapping.image_y(peak.y0 * to_net_y), 0.0, h);
      box.y1 = std::clamp(mapping.image_y(peak.y1 * to_net_y), 0.0, h);
      box.score = peak.score;
      if (!(box.x1 > box.x0 && box.y1 > box.y0)) continue;  // wholly in the letterbox border
      boxes.push_back(box);

      const double u = mapping.image_pixel_x((peak.x + 0.5) * to_net_x - 0.5);
      const double v = mapping.image_pixel_y((peak.y + 0.5) * to_net_y - 0.5);
      const int ui = std::clamp(static_cast<int>(std::lround(u)), 0, z.cols - 1);
      const int vi = std::clamp(static_cast<int>(std::lround(v)), 0, z.rows - 1);
      int used = 0;
      const std::optional<double> d = peak_depth(z, ui, vi, camera->fx, &used);
      if (!d) continue;
      Handle handle;
      // Eq. 1 of the paper: the pixel's ray scaled to depth d, in the camera optical frame.
      const Eigen::Vector3d p_camera = back_project(*camera, Eigen::Vector2d(u, v), *d);
      handle.position = camera->T_base_camera * p_camera;
      const std::optional<Eigen::Quaterniond> q_camera =
          orientation_at(heatmap, peak, orientation_window_, order_);
      if (q_camera) {
        const Eigen::Quaterniond q_base(camera->T_base_camera.rotation() *
                                        q_camera->toRotationMatrix());
        handle.orientation = q_base.normalized();
        handle.axis = *handle.orientation * Eigen::Vector3d::UnitX();
        // The lever's free end, image left or right (optical x: right); a knob's x axis points
        // out of the door, towards the camera, and says nothing about a side.
        const Eigen::Vector3d x_camera = *q_camera * Eigen::Vector3d::UnitX();
        if (std::abs(x_camera.x()) > std::abs(x_camera.z()))
          handle.side = x_camera.x() < 0 ? "left" : "right";
      }
      handle.score = peak.score;
      handle.cue = "heatmap";
      handle.points = used;
      handles.push_back(std::move(handle));
    }
    ctx.emplace(kHandles, std::move(handles));
    ctx.emplace(kBoxes, std::move(boxes));
  }

 private:
  Preprocess pre_;
  OnnxModel model_;
  HeatmapLayout layout_ = HeatmapLayout::Nchw;
  bool sigmoid_;
  double depth_max_m_;
  QuaternionOrder order_;
  double min_score_;
  int max_handles_;
  double region_fraction_;
  // Depth at the peak pixel (ui, vi), see `depth_from` above.
  std::optional<double> peak_depth(const cv::Mat& z, int ui, int vi, double fx, int* used) const {
    std::optional<double> d = median_depth(z, ui, vi, depth_window_, min_depth_pixels_, used);
    if (!front_ || !d) return d;
    constexpr int kMaxWindowPx = 100;
    const int radius = std::clamp(static_cast<int>(std::lround(fx * handle_window_m_ / *d)),
                                  depth_window_, kMaxWindowPx);
    d = depth_quantile(z, ui, vi, radius, min_depth_pixels_, front_quantile_, used);
    if (d) *d += surface_offset_m_;
    return d;
  }

  int depth_window_;
  bool front_;
  double handle_window_m_, front_quantile_, surface_offset_m_;
  int min_depth_pixels_, orientation_window_;
};

}  // namespace

graph::NodeSpec handle_heatmap_spec() {
  return graph::SpecBuilder(
             "detect.handle_heatmap",
             "Handle position (depth + intrinsics) and orientation quaternion from a "
             "5-channel heat-map network run by OpenCV DNN.")
      .input(kImage)
      .input(kDepth)
      .input(kCamera)
      .output(kHandles)
      .output(kBoxes)
      .param_string("model", std::nullopt, "ONNX file of the handle network (5-channel output)")
      .param_list("input_size", std::vector<double>{448, 448}, 2, "px",
                  "[width, height] of the network input", 8, 8192)
      .param_enum("resize", "stretch", {"stretch", "letterbox"},
                  "image -> network input: stretch both axes, or keep the aspect and pad")
      .param_double("pad_value", 0, "grey level", 0, 255, "letterbox border colour")
      .param_bool("swap_rb", true, "feed RGB (false: BGR)")
      .param_enum("input_channels", "rgb", {"rgb", "rgbd"},
                  "rgbd: a 4th input plane, depth min(d, depth_max_m) / depth_max_m (holes 0), "
                  "placed like the colour (nearest neighbour)")
      .param_double("depth_max_m", 8.0, "m", 0.1, 100,
                    "depth normalisation of input_channels rgbd (learn/handle_net.py)")
      .param_enum("layout", "auto", {"auto", "nchw", "nhwc"},
                  "output layout, [1, 5, H, W] or [1, H, W, 5]; auto from the shape")
      .param_enum("activation", "none", {"none", "sigmoid"},
                  "apply a sigmoid to channel 0 (a network that puts out logits)")
      .param_enum("quaternion_order", "xyzw", {"xyzw", "wxyz"},
                  "order of the quaternion in channels 1-4 (camera optical frame)")
      .param_double("min_score", 0.5, "", 0, 1, "minimum centre probability of a handle")
      .param_int("max_handles", 1, "", 1, 100, "at most this many handles per frame")
      .param_double(
          "region_fraction", 0.5, "", 0.01, 1,
          "a peak's region (box, suppression) = connected pixels >= this x its probability")
      .param_enum("depth_from", "front", {"front", "median"},
                  "front: the nearest surface around the peak (front_quantile within "
                  "handle_window_m) + surface_offset_m; median: the median within depth_window_px")
      .param_int("depth_window_px", 3, "px", 0, 50,
                 "median of the valid depths within this radius of the peak (depth_from median; "
                 "front: the first estimate that sizes handle_window_m)")
      .param_double("handle_window_m", 0.03, "m", 0.005, 0.5,
                    "depth_from front: radius around the peak searched for the handle's surface "
                    "(about a lever's half length; the handle is the nearest thing there)")
      .param_double("front_quantile", 0.1, "", 0, 1,
                    "depth_from front: this quantile of the window's depths is the surface "
                    "(0.1: robust to a few near outliers, on the bar even when it fills a "
                    "quarter of the window)")
      .param_double("surface_offset_m", 0.01, "m", 0, 0.1,
                    "depth_from front: added to the surface depth (a 2 cm bar's axis lies 1 cm "
                    "behind its front)")
      .param_int("min_depth_pixels", 3, "", 1, 10000,
                 "fewer valid depths in the window: no 3D handle for that peak (the box stays)")
      .param_int("orientation_window_px", 1, "px", 0, 50,
                 "radius (heat-map pixels) of the probability-weighted quaternion mean")
      .example(kExample)
      .make<HandleHeatmap>();
}

}  // namespace lintel::detect
