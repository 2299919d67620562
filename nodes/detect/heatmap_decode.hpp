// Decoding of the handle network's 5-channel output (Mochurad et al., door-handle-cnn-rgbd:
// MobileIsometryDet, output 448 x 448 x 5): channel 0 is the probability that a pixel is the
// handle centre (their Fig. 5), channels 1-4 the handle's orientation as a quaternion, read at
// the centre. Free functions so tests reach each step without a network.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lintel::detect {

enum class HeatmapLayout { Nchw, Nhwc };
enum class QuaternionOrder { Xyzw, Wxyz };

struct Heatmap {
  cv::Mat probability;                // CV_32F, rows x cols of the output
  std::array<cv::Mat, 4> quaternion;  // CV_32F each, in the network's channel order
};

// The layout of a network output of `shape`: [1, 5, H, W] (NCHW) or [1, H, W, 5] (NHWC, the
// TensorFlow convention of the paper). nullopt when it is neither.
std::optional<HeatmapLayout> detect_heatmap_layout(const std::vector<int>& shape);
// Splits `output` into its channels (copies). `sigmoid`: the network gives logits.
Heatmap split_heatmap(const cv::Mat& output, HeatmapLayout layout, bool sigmoid);

struct HeatmapPeak {
  double x = 0, y = 0;                 // sub-pixel centre, heat-map pixels (integer = pixel centre)
  int px = 0, py = 0;                  // the peak pixel
  double score = 0;                    // probability at the peak pixel
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // region around it, heat-map pixels, [x0, x1) x [y0, y1)
};

// Peaks of the probability map scoring at least `min_score`, best first, at most `max_peaks`.
// Each peak's region is the 8-connected set of pixels at least `region_fraction` x its score;
// a later peak must lie outside every earlier region (non-maximum suppression on the map).
std::vector<HeatmapPeak> find_peaks(const cv::Mat& probability, double min_score, int max_peaks,
                                    double region_fraction);

// Sub-pixel offset of a maximum at the middle of three samples, in -0.5..0.5: the vertex of the
// parabola through the logarithms of the samples when all are positive (exact for a Gaussian
// peak, the shape a heat-map network is trained to put out), else through the samples.
double subpixel_offset(double left, double centre, double right);

// Median of the valid depths (finite, > 0) in the (2 radius + 1)^2 window around (u, v);
// nullopt when fewer than `min_count` are valid. `used` receives their number.
std::optional<double> median_depth(const cv::Mat& depth, int u, int v, int radius, int min_count,
                                   int* used = nullptr);

// The `quantile` (0..1) of the valid depths in the (2 radius + 1)^2 window around (u, v), e.g.
// 0.1 for the nearest surface there; nullopt when fewer than `min_count` are valid.
std::optional<double> depth_quantile(const cv::Mat& depth, int u, int v, int radius, int min_count,
                                     double quantile, int* used = nullptr);

// The orientation at a peak: the quaternion channels averaged over the (2 radius + 1)^2 window
// weighted by the probability, each sign-aligned with the peak pixel's (q and -q are one
// rotation), then normalised. nullopt when the peak pixel's quaternion is (near) zero.
std::optional<Eigen::Quaterniond> orientation_at(const Heatmap& heatmap, const HeatmapPeak& peak,
                                                 int radius, QuaternionOrder order);

}  // namespace lintel::detect
