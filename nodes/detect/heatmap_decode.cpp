#include "nodes/detect/heatmap_decode.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graph/node.hpp"

namespace lintel::detect {

std::optional<HeatmapLayout> detect_heatmap_layout(const std::vector<int>& shape) {
  if (shape.size() != 4 || shape[0] != 1) return std::nullopt;
  if (shape[1] == 5 && shape[2] > 1 && shape[3] > 1) return HeatmapLayout::Nchw;
  if (shape[3] == 5 && shape[1] > 1 && shape[2] > 1) return HeatmapLayout::Nhwc;
  return std::nullopt;
}

Heatmap split_heatmap(const cv::Mat& output, HeatmapLayout layout, bool sigmoid) {
  if (output.dims != 4 || output.type() != CV_32F || !output.isContinuous())
    throw graph::NodeError("the handle network's output is not a 4-D float tensor");
  const int rows = layout == HeatmapLayout::Nchw ? output.size[2] : output.size[1];
  const int cols = layout == HeatmapLayout::Nchw ? output.size[3] : output.size[2];
  const float* data = output.ptr<float>();
  std::array<cv::Mat, 5> channels;
  for (int c = 0; c < 5; ++c) {
    channels[c].create(rows, cols, CV_32F);
    for (int r = 0; r < rows; ++r) {
      float* dst = channels[c].ptr<float>(r);
      for (int col = 0; col < cols; ++col) {
        const std::size_t index = layout == HeatmapLayout::Nchw
                                      ? (static_cast<std::size_t>(c) * rows + r) * cols + col
                                      : (static_cast<std::size_t>(r) * cols + col) * 5 + c;
        dst[col] = data[index];
      }
    }
  }
  if (sigmoid) {
    cv::Mat negated = -channels[0];
    cv::exp(negated, negated);
    channels[0] = 1.0 / (1.0 + negated);
  }
  for (int c = 0; c < 5; ++c)
    if (cv::checkRange(channels[c]) == false)
      throw graph::NodeError("the handle network's output channel " + std::to_string(c) +
                             " holds a value that is not finite");
  return {channels[0], {channels[1], channels[2], channels[3], channels[4]}};
}

std::vector<HeatmapPeak> find_peaks(const cv::Mat& probability, double min_score, int max_peaks,
                                    double region_fraction) {
  std::vector<HeatmapPeak> peaks;
  cv::Mat free_mask(probability.size(), CV_8U, cv::Scalar(255));  // not yet in a region
  std::vector<cv::Point> stack;
  while (static_cast<int>(peaks.size()) < max_peaks) {
    double best = 0;
    cv::Point at;
    cv::minMaxLoc(probability, nullptr, &best, nullptr, &at, free_mask);
    if (at.x < 0 || at.y < 0 || !(best >= min_score)) break;
    HeatmapPeak peak;
    peak.px = at.x;
    peak.py = at.y;
    peak.score = best;
    // The peak's region: 8-connected pixels of at least region_fraction x its score.
    const auto floor_value = static_cast<float>(region_fraction * best);
    int x0 = at.x, x1 = at.x, y0 = at.y, y1 = at.y;
    stack.assign(1, at);
    free_mask.at<uchar>(at) = 0;
    while (!stack.empty()) {
      const cv::Point p = stack.back();
      stack.pop_back();
      x0 = std::min(x0, p.x);
      x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y);
      y1 = std::max(y1, p.y);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const cv::Point q(p.x + dx, p.y + dy);
          if (q.x < 0 || q.y < 0 || q.x >= probability.cols || q.y >= probability.rows) continue;
          if (free_mask.at<uchar>(q) == 0 || probability.at<float>(q) < floor_value) continue;
          free_mask.at<uchar>(q) = 0;
          stack.push_back(q);
        }
    }
    peak.x0 = x0;
    peak.y0 = y0;
    peak.x1 = x1 + 1;
    peak.y1 = y1 + 1;
    const auto sample = [&](int x, int y) {
      return static_cast<double>(probability.at<float>(y, x));
    };
    peak.x = at.x;
    peak.y = at.y;
    if (at.x > 0 && at.x + 1 < probability.cols)
      peak.x += subpixel_offset(sample(at.x - 1, at.y), best, sample(at.x + 1, at.y));
    if (at.y > 0 && at.y + 1 < probability.rows)
      peak.y += subpixel_offset(sample(at.x, at.y - 1), best, sample(at.x, at.y + 1));
    peaks.push_back(peak);
  }
  return peaks;
}

double subpixel_offset(double left, double centre, double right) {
  if (left > 0 && centre > 0 && right > 0) {
    left = std::log(left);
    centre = std::log(centre);
    right = std::log(right);
  }
  const double curvature = left - 2 * centre + right;
  if (!(curvature < 0)) return 0;  // flat or not a maximum: stay on the pixel
  return std::clamp(0.5 * (left - right) / curvature, -0.5, 0.5);
}

std::optional<double> median_depth(const cv::Mat& depth, int u, int v, int radius, int min_count,
                                   int* used) {
  std::vector<float> values;
  for (int y = std::max(0, v - radius); y <= std::min(depth.rows - 1, v + radius); ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = std::max(0, u - radius); x <= std::min(depth.cols - 1, u + radius); ++x)
      if (std::isfinite(row[x]) && row[x] > 0) values.push_back(row[x]);
  }
  if (used) *used = static_cast<int>(values.size());
  if (values.empty() || static_cast<int>(values.size()) < min_count) return std::nullopt;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    const float below =
        *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
    median = 0.5 * (median + below);
  }
  return median;
}

std::optional<double> depth_quantile(const cv::Mat& depth, int u, int v, int radius, int min_count,
                                     double quantile, int* used) {
  std::vector<float> values;
  for (int y = std::max(0, v - radius); y <= std::min(depth.rows - 1, v + radius); ++y) {
    const float* row = depth.ptr<float>(y);
    for (int x = std::max(0, u - radius); x <= std::min(depth.cols - 1, u + radius); ++x)
      if (std::isfinite(row[x]) && row[x] > 0) values.push_back(row[x]);
  }
  if (used) *used = static_cast<int>(values.size());
  if (values.empty() || static_cast<int>(values.size()) < min_count) return std::nullopt;
  const auto k = static_cast<std::ptrdiff_t>(
      std::floor(std::clamp(quantile, 0.0, 1.0) * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[static_cast<std::size_t>(k)];
}

std::optional<Eigen::Quaterniond> orientation_at(const Heatmap& heatmap, const HeatmapPeak& peak,
                                                 int radius, QuaternionOrder order) {
  const auto read = [&](int x, int y) {
    Eigen::Vector4d raw;
    for (int c = 0; c < 4; ++c) raw[c] = heatmap.quaternion[c].at<float>(y, x);
    // Stored as (x, y, z, w) for Eigen's coeffs() order.
    return order == QuaternionOrder::Xyzw ? raw : Eigen::Vector4d(raw[1], raw[2], raw[3], raw[0]);
  };
  const Eigen::Vector4d reference = read(peak.px, peak.py);
  if (reference.norm() < 1e-6) return std::nullopt;
  Eigen::Vector4d sum = Eigen::Vector4d::Zero();
  const cv::Mat& p = heatmap.probability;
  for (int y = std::max(0, peak.py - radius); y <= std::min(p.rows - 1, peak.py + radius); ++y)
    for (int x = std::max(0, peak.px - radius); x <= std::min(p.cols - 1, peak.px + radius); ++x) {
      Eigen::Vector4d q = read(x, y);
      if (q.dot(reference) < 0) q = -q;
      sum += std::max(0.0f, p.at<float>(y, x)) * q;
    }
  if (sum.norm() < 1e-9) sum = reference;
  sum.normalize();
  return Eigen::Quaterniond(sum[3], sum[0], sum[1], sum[2]);
}

}  // namespace lintel::detect
