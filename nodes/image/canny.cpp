// Canny edges (DRC poster, section A, third step: "Canny edge detector is applied to segment
// out the edges"), cv::Canny on the grey image.
// Departures: the poster gives no thresholds. Besides fixed thresholds (OpenCV units: the
// Sobel response, 4 x the grey-level step for aperture 3) there is an automatic mode, the
// default, so arbitrary photos work untuned: high = max(auto_high_factor x median gradient
// magnitude, response to a step of auto_min_contrast grey levels), low = auto_low_ratio x high.
// The median gradient magnitude of an image is dominated by noise and fine texture (most pixels
// are not on edges), so the thresholds follow the noise level; the floor keeps a flat synthetic
// image from turning its rounding noise into edges. Colour input is converted to grey.
// Inputs:  image   Image   grey8 or BGR8
// Outputs: edges   Image   CV_8UC1, 255 on edges, 0 elsewhere
// Params:  automatic true, auto_high_factor 4, auto_min_contrast 12, auto_low_ratio 0.4,
//          low_threshold 50, high_threshold 150 (fixed mode), aperture 3, l2_gradient false
// Example:
//   - id: edges
//     type: image.canny
//     params: {automatic: true}
//     inputs: {image: smooth.image}
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {
namespace {

// Sobel response to a unit step, per aperture: the sum of the derivative kernel's positive
// taps times the sum of the smoothing kernel ([1 2 1], [1 4 6 4 1], [1 6 15 20 15 6 1]).
double sobel_step_gain(int aperture) {
  switch (aperture) {
    case 5:
      return 3.0 * 16.0;
    case 7:
      return 10.0 * 64.0;
    default:
      return 4.0;
  }
}

// Median gradient magnitude of `grey` in grey levels of step (Sobel response / gain), from a
// histogram with 0.25-level bins.
double median_gradient_levels(const cv::Mat& grey, const CannyParams& params) {
  cv::Mat dx, dy;
  cv::Sobel(grey, dx, CV_32F, 1, 0, params.aperture, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::Sobel(grey, dy, CV_32F, 0, 1, params.aperture, 1.0, 0.0, cv::BORDER_REPLICATE);
  constexpr double kBin = 0.25;
  constexpr int kBins = 4096;  // up to 1024 levels: L1 of a 255 step in x and y is 510
  std::vector<std::uint32_t> histogram(kBins, 0);
  const double to_bins = 1.0 / (sobel_step_gain(params.aperture) * kBin);
  for (int r = 0; r < grey.rows; ++r) {
    const float* gx = dx.ptr<float>(r);
    const float* gy = dy.ptr<float>(r);
    for (int c = 0; c < grey.cols; ++c) {
      const double m =
          params.l2_gradient ? std::hypot(gx[c], gy[c]) : std::abs(gx[c]) + std::abs(gy[c]);
      ++histogram[std::min(kBins - 1, static_cast<int>(m * to_bins))];
    }
  }
  const std::size_t half = grey.total() / 2;
  std::size_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += histogram[b];
    if (seen > half) return (b + 0.5) * kBin;
  }
  return kBins * kBin;
}

}  // namespace

CannyThresholds canny_thresholds(const cv::Mat& grey, const CannyParams& params) {
  if (!params.automatic) return {.low = params.low_threshold, .high = params.high_threshold};
  const double levels = std::max(params.auto_min_contrast,
                                 params.auto_high_factor * median_gradient_levels(grey, params));
  const double high = levels * sobel_step_gain(params.aperture);
  return {.low = params.auto_low_ratio * high, .high = high};
}

cv::Mat canny(const cv::Mat& image, const CannyParams& params) {
  if (params.aperture != 3 && params.aperture != 5 && params.aperture != 7)
    throw graph::NodeError("aperture must be 3, 5 or 7, not " + std::to_string(params.aperture));
  const cv::Mat grey = to_grey(image, "input 'image'");
  const CannyThresholds t = canny_thresholds(grey, params);
  cv::Mat edges;
  cv::Canny(grey, edges, t.low, t.high, params.aperture, params.l2_gradient);
  return edges;
}

namespace {

constexpr graph::Input<Image> kIn{"image", "image to find edges in (grey8 or BGR8)"};
constexpr graph::Output<Image> kOut{"edges", "edge map, CV_8UC1: 255 on edges, 0 elsewhere"};

constexpr const char* kExample = R"(- id: edges
  type: image.canny
  params: {automatic: true}
  inputs: {image: smooth.image}
)";

class Canny final : public graph::Node {
 public:
  explicit Canny(const graph::Params& p)
      : params_{.automatic = p.get_bool("automatic"),
                .low_threshold = p.get_double("low_threshold"),
                .high_threshold = p.get_double("high_threshold"),
                .auto_high_factor = p.get_double("auto_high_factor"),
                .auto_min_contrast = p.get_double("auto_min_contrast"),
                .auto_low_ratio = p.get_double("auto_low_ratio"),
                .aperture = static_cast<int>(p.get_int("aperture")),
                .l2_gradient = p.get_bool("l2_gradient")} {
    if (params_.aperture % 2 == 0)
      throw graph::NodeError("aperture must be 3, 5 or 7, not " + std::to_string(params_.aperture));
    if (!params_.automatic && params_.low_threshold > params_.high_threshold)
      throw graph::NodeError("low_threshold (" + std::to_string(params_.low_threshold) +
                             ") must not exceed high_threshold (" +
                             std::to_string(params_.high_threshold) + ")");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto in = ctx.get(kIn);
    if (!in) throw graph::NodeError("input 'image' is missing");
    ctx.emplace(kOut, Image{canny(in->mat, params_)});
  }

 private:
  CannyParams params_;
};

}  // namespace

graph::NodeSpec canny_spec() {
  return graph::SpecBuilder("image.canny", "Canny edge map, with automatic thresholds by default.")
      .input(kIn)
      .output(kOut)
      .param_bool("automatic", true,
                  "thresholds from the image's median gradient magnitude (see auto_*); false: "
                  "low_threshold and high_threshold as given")
      .param_double("low_threshold", 50, "Sobel units", 0, 1e6,
                    "fixed mode: hysteresis low threshold (cv::Canny units)")
      .param_double("high_threshold", 150, "Sobel units", 0, 1e6,
                    "fixed mode: hysteresis high threshold (cv::Canny units)")
      .param_double("auto_high_factor", 4, "", 0.1, 100,
                    "automatic: high threshold = this x the median gradient magnitude")
      .param_double("auto_min_contrast", 12, "grey levels", 0, 255,
                    "automatic: the high threshold is at least the response to a step this high")
      .param_double("auto_low_ratio", 0.4, "", 0.01, 1, "automatic: low = this x high")
      .param_int("aperture", 3, "px", 3, 7, "Sobel aperture: 3, 5 or 7")
      .param_bool("l2_gradient", false, "use the L2 gradient magnitude instead of L1")
      .example(kExample)
      .make<Canny>();
}

}  // namespace lintel::image
