// Resizes each image to a fixed working resolution before the 2D chain (DRC poster, section A,
// before its first step), and scales the camera with it, so every later step sees the same
// scene geometry in pixels whatever the photo's size.
// Departures: the poster works on the Atlas head camera's fixed resolution and has no such
// step. Photos come at any size (DoorDetect: 256 to 4608 px), and the chain has quantities
// that only exist in pixels (the bilateral window, Sobel aperture, Hough accumulator cells and
// votes, Canny's one-pixel edges, gaps bridged): run on photos of different sizes they
// describe different parts of the scene, so the same photo at 0.5x, 1x and 2x gave different
// boxes, and at 1440x1920 the chain spent its time on pixels that carry no door edge. Here the
// longer side becomes long_side_px (640: the poster's camera class, and ~10 ms for the chain);
// all pixel parameters downstream are therefore in working pixels, i.e. fixed fractions of the
// image (docs/image.md lists them). Smaller images are enlarged too (`upscale`, default on):
// interpolation adds no detail, but it keeps those pixel quantities the same fraction of the
// scene, which is what makes the boxes agree across sizes (measured in docs/image.md), and it
// costs no more than a photo of the working size. Shrinking uses cv::INTER_AREA (every input
// pixel contributes: no aliasing of fine texture into false edges), enlarging INTER_LINEAR.
// Boxes found here go back to the input's pixels with image.map_to_input.
// Inputs:  image   Image   any size, BGR8 / grey8 (any type cv::resize takes)
//          camera  Camera  intrinsics of `image` (optional)
// Outputs: image   Image   the image at the working size (the same matrix when already there)
//          camera  Camera  intrinsics for the working size (fx, fy, cx, cy, width, height
//                          scaled; distortion and pose kept); unknown when none came in
// Params:  long_side_px 640 (0 = keep every image's size), upscale true
// Example:
//   - id: work
//     type: image.resize
//     params: {long_side_px: 640}
//     inputs: {image: input.image, camera: input.camera}
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {

cv::Size working_size(cv::Size input, const ResizeParams& params) {
  const int long_side = std::max(input.width, input.height);
  if (params.long_side_px <= 0 || long_side <= 0 || long_side == params.long_side_px) return input;
  if (long_side < params.long_side_px && !params.upscale) return input;
  const double scale = static_cast<double>(params.long_side_px) / long_side;
  const auto side = [scale](int pixels) {
    return std::max(1, static_cast<int>(std::lround(pixels * scale)));
  };
  return {side(input.width), side(input.height)};
}

cv::Mat resize_to(const cv::Mat& image, cv::Size size) {
  if (image.size() == size) return image;
  const bool shrinking = size.area() < image.size().area();
  cv::Mat out;
  cv::resize(image, out, size, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

Eigen::Vector2d map_point(const Eigen::Vector2d& p, cv::Size from, cv::Size to) {
  const double sx = static_cast<double>(to.width) / from.width;
  const double sy = static_cast<double>(to.height) / from.height;
  return {(p.x() + 0.5) * sx - 0.5, (p.y() + 0.5) * sy - 0.5};
}

Segment2D map_segment(const Segment2D& s, cv::Size from, cv::Size to) {
  return {map_point(s.a, from, to), map_point(s.b, from, to)};
}

Box map_box(const Box& box, cv::Size from, cv::Size to) {
  const Eigen::Vector2d p0 = map_point({box.x0, box.y0}, from, to);
  const Eigen::Vector2d p1 = map_point({box.x1, box.y1}, from, to);
  const double w = to.width, h = to.height;
  return {.class_name = box.class_name,
          .x0 = std::clamp(p0.x(), 0.0, w),
          .y0 = std::clamp(p0.y(), 0.0, h),
          .x1 = std::clamp(p1.x(), 0.0, w),
          .y1 = std::clamp(p1.y(), 0.0, h),
          .score = box.score};
}

Camera scale_camera(const Camera& camera, cv::Size from, cv::Size to) {
  Camera out = camera;
  const double sx = static_cast<double>(to.width) / from.width;
  const double sy = static_cast<double>(to.height) / from.height;
  out.fx = camera.fx * sx;
  out.fy = camera.fy * sy;
  out.cx = (camera.cx + 0.5) * sx - 0.5;
  out.cy = (camera.cy + 0.5) * sy - 0.5;
  if (camera.width > 0 && camera.height > 0) out.width = to.width, out.height = to.height;
  return out;
}

namespace {

constexpr graph::Input<Image> kImageIn{"image", "the image at its own size"};
constexpr graph::Input<Camera> kCameraIn{"camera", "intrinsics of the image (optional)"};
constexpr graph::Output<Image> kImageOut{"image", "the image at the working size"};
constexpr graph::Output<Camera> kCameraOut{"camera", "intrinsics scaled to the working size"};

constexpr const char* kExample = R"(- id: work
  type: image.resize
  params: {long_side_px: 640}
  inputs: {image: input.image, camera: input.camera}
)";

class Resize final : public graph::Node {
 public:
  explicit Resize(const graph::Params& p)
      : params_{.long_side_px = static_cast<int>(p.get_int("long_side_px")),
                .upscale = p.get_bool("upscale")} {
    if (params_.long_side_px > 0 && params_.long_side_px < 32)
      throw graph::NodeError("long_side_px must be 0 (keep the input size) or at least 32, not " +
                             std::to_string(params_.long_side_px));
  }

  void process(graph::ProcessContext& ctx) override {
    const auto in = ctx.get(kImageIn);
    if (!in) throw graph::NodeError("input 'image' is missing");
    if (in->mat.empty())
      throw graph::NodeError("input 'image' is empty (0 x 0 pixels): nothing to resize");
    const cv::Size size = working_size(in->mat.size(), params_);
    if (size == in->mat.size()) {
      ctx.set(kImageOut, in);  // no copy: packets are shared and const
    } else {
      ctx.emplace(kImageOut, Image{resize_to(in->mat, size)});
    }
    const auto camera = ctx.get(kCameraIn);
    ctx.emplace(kCameraOut, camera ? scale_camera(*camera, in->mat.size(), size) : Camera{});
  }

 private:
  ResizeParams params_;
};

}  // namespace

graph::NodeSpec resize_spec() {
  return graph::SpecBuilder("image.resize",
                            "Resizes to a working resolution (longer side) and scales the camera.")
      .input(kImageIn)
      .input(kCameraIn, /*optional=*/true)
      .output(kImageOut)
      .output(kCameraOut)
      .param_int("long_side_px", 640, "px", 0, 16384,
                 "longer side of the working image; pixel parameters downstream are in these "
                 "pixels (0: keep each image's own size)")
      .param_bool("upscale", true,
                  "enlarge images smaller than the working size too, so pixel parameters "
                  "downstream stay the same fraction of the image")
      .example(kExample)
      .make<Resize>();
}

}  // namespace lintel::image
