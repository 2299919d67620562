// Histogram equalisation to a grey image (DRC poster, section A, first step: "histogram
// equalization is performed initially to increase the contrast of the image").
// Departures: the poster names plain (global) equalisation (`global`). The default is CLAHE
// (contrast-limited adaptive equalisation, per tile): global equalisation has no bound on its
// gain, so a wall that fills most of the histogram has its fine texture stretched over the
// whole grey range and Canny then traces the texture (seen on the synthetic door scenes of
// tests/image/: hundreds of texture segments instead of the door's four). CLAHE's clip limit
// bounds that gain to about clip_limit. `none` only converts to grey. Colour input is converted to
// grey first: every later 2D step works on intensity edges. Inputs:  image   Image   BGR8, BGRA8 or
// grey8 Outputs: image   Image   grey8 (CV_8UC1), same size Params:  method global|clahe|none
// (clahe), clip_limit 2.0, tile_grid 8 Example:
//   - id: equalize
//     type: image.equalize
//     params: {method: clahe}
//     inputs: {image: input.image}
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {

cv::Mat to_grey(const cv::Mat& image, const std::string& what) {
  if (image.empty()) throw graph::NodeError(what + " is empty (0 x 0 pixels): nothing to process");
  if (image.depth() != CV_8U) {
    throw graph::NodeError(what +
                           " must be 8-bit (CV_8UC1 grey or CV_8UC3 BGR), but its depth is " +
                           std::to_string(image.depth()) + " (OpenCV depth code)");
  }
  cv::Mat grey;
  switch (image.channels()) {
    case 1:
      return image;
    case 3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      return grey;
    case 4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      return grey;
    default:
      break;
  }
  throw graph::NodeError(what + " has " + std::to_string(image.channels()) +
                         " channels; expected 1 (grey), 3 (BGR) or 4 (BGRA)");
}

cv::Mat equalize(const cv::Mat& image, const EqualizeParams& params) {
  const cv::Mat grey = to_grey(image, "input 'image'");
  cv::Mat out;
  switch (params.method) {
    case EqualizeMethod::Global:
      cv::equalizeHist(grey, out);
      break;
    case EqualizeMethod::Clahe: {
      // One CLAHE object per call: the node is stateless and may run on several frames at once.
      auto clahe = cv::createCLAHE(params.clip_limit, cv::Size(params.tile_grid, params.tile_grid));
      clahe->apply(grey, out);
      break;
    }
    case EqualizeMethod::None:
      out = grey.data == image.data ? grey.clone() : grey;
      break;
  }
  return out;
}

namespace {

constexpr graph::Input<Image> kIn{"image", "image to equalise (BGR8, BGRA8 or grey8)"};
constexpr graph::Output<Image> kOut{"image", "equalised grey image (CV_8UC1), same size"};

constexpr const char* kExample = R"(- id: equalize
  type: image.equalize
  params: {method: clahe}
  inputs: {image: input.image}
)";

EqualizeMethod method_from(const std::string& name) {
  if (name == "clahe") return EqualizeMethod::Clahe;
  if (name == "none") return EqualizeMethod::None;
  return EqualizeMethod::Global;
}

class Equalize final : public graph::Node {
 public:
  explicit Equalize(const graph::Params& p)
      : params_{.method = method_from(p.get_string("method")),
                .clip_limit = p.get_double("clip_limit"),
                .tile_grid = static_cast<int>(p.get_int("tile_grid"))} {}

  void process(graph::ProcessContext& ctx) override {
    const auto in = ctx.get(kIn);
    if (!in) throw graph::NodeError("input 'image' is missing");
    ctx.emplace(kOut, Image{equalize(in->mat, params_)});
  }

 private:
  EqualizeParams params_;
};

}  // namespace

graph::NodeSpec equalize_spec() {
  return graph::SpecBuilder("image.equalize",
                            "Histogram equalisation (global or CLAHE) to a grey image.")
      .input(kIn)
      .output(kOut)
      .param_enum("method", "clahe", {"global", "clahe", "none"},
                  "clahe: contrast-limited per tile (gain bounded by clip_limit); global: "
                  "cv::equalizeHist (the poster); none: grey conversion only")
      .param_double("clip_limit", 2.0, "", 0.1, 100,
                    "CLAHE contrast limit, in multiples of the mean histogram bin")
      .param_int("tile_grid", 8, "tiles", 1, 64, "CLAHE tiles per image side")
      .example(kExample)
      .make<Equalize>();
}

}  // namespace lintel::image
