// Edge-preserving smoothing (DRC poster, section A, second step: "bilateral filtering is done
// to smoothen the image and reduce noise"), cv::bilateralFilter.
// Departures: the poster gives no parameters. Defaults (diameter 5 px, sigma_color 40 grey
// levels, sigma_space 3 px) flatten sensor noise and fine texture while a door edge (a step
// of tens of grey levels after equalisation) survives; they keep the whole 2D stage above
// 60 Hz on 640x480 on one core (docs/image.md, docs/benchmarks.md). The cost grows with
// diameter_px squared.
// Inputs:  image   Image   grey8 or BGR8
// Outputs: image   Image   same type and size
// Params:  diameter_px 5, sigma_color 40, sigma_space_px 3
// Example:
//   - id: smooth
//     type: image.bilateral
//     params: {diameter_px: 5, sigma_color: 40, sigma_space_px: 3}
//     inputs: {image: equalize.image}
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {

cv::Mat bilateral(const cv::Mat& image, const BilateralParams& params) {
  if (image.empty())
    throw graph::NodeError("input 'image' is empty (0 x 0 pixels): nothing to filter");
  if (image.type() != CV_8UC1 && image.type() != CV_8UC3) {
    throw graph::NodeError("input 'image' must be CV_8UC1 (grey) or CV_8UC3 (BGR), but it has " +
                           std::to_string(image.channels()) + " channel(s) of depth code " +
                           std::to_string(image.depth()));
  }
  cv::Mat out;  // bilateralFilter cannot work in place
  cv::bilateralFilter(image, out, params.diameter_px, params.sigma_color, params.sigma_space_px,
                      cv::BORDER_REPLICATE);
  return out;
}

namespace {

constexpr graph::Input<Image> kIn{"image", "image to smooth (grey8 or BGR8)"};
constexpr graph::Output<Image> kOut{"image", "smoothed image, same type and size"};

constexpr const char* kExample = R"(- id: smooth
  type: image.bilateral
  params: {diameter_px: 5, sigma_color: 40, sigma_space_px: 3}
  inputs: {image: equalize.image}
)";

class Bilateral final : public graph::Node {
 public:
  explicit Bilateral(const graph::Params& p)
      : params_{.diameter_px = static_cast<int>(p.get_int("diameter_px")),
                .sigma_color = p.get_double("sigma_color"),
                .sigma_space_px = p.get_double("sigma_space_px")} {}

  void process(graph::ProcessContext& ctx) override {
    const auto in = ctx.get(kIn);
    if (!in) throw graph::NodeError("input 'image' is missing");
    ctx.emplace(kOut, Image{bilateral(in->mat, params_)});
  }

 private:
  BilateralParams params_;
};

}  // namespace

graph::NodeSpec bilateral_spec() {
  return graph::SpecBuilder("image.bilateral", "Edge-preserving bilateral smoothing.")
      .input(kIn)
      .output(kOut)
      .param_int("diameter_px", 5, "px", 1, 31,
                 "neighbourhood diameter; cost grows with its square (9 is ~3x slower than 5)")
      .param_double("sigma_color", 40, "grey levels", 0.1, 1000,
                    "intensity differences well below this are smoothed, steps well above kept")
      .param_double("sigma_space_px", 3, "px", 0.1, 100, "spatial Gaussian sigma")
      .example(kExample)
      .make<Bilateral>();
}

}  // namespace lintel::image
