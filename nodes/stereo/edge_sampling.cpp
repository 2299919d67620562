#include "nodes/stereo/edge_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nodes/stereo/stereo_geometry.hpp"

namespace lintel::stereo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double median(std::vector<double>& values) {
  if (values.empty()) return kNaN;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

struct RowDepth {
  Eigen::Vector2d pixel;
  double left = kNaN, right = kNaN, both = kNaN;
};

}  // namespace

EdgeSamples sample_edge(const Segment2D& segment, const cv::Mat& points, const Camera& camera,
                        const EdgeSamplingOptions& options) {
  EdgeSamples out;
  const double length = segment.length();
  const int steps = std::max(1, static_cast<int>(length / std::max(0.5, options.step_px)));
  std::vector<RowDepth> rows;
  rows.reserve(steps + 1);
  std::vector<double> left, right, both;
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d pixel =
        segment.a + (segment.b - segment.a) * (static_cast<double>(k) / steps);
    const int u = static_cast<int>(std::lround(pixel.x()));
    const int v = static_cast<int>(std::lround(pixel.y()));
    if (v < 0 || v >= points.rows) continue;
    const auto* row = points.ptr<cv::Vec3f>(v);
    left.clear();
    right.clear();
    for (int offset = options.gap_px + 1; offset <= options.gap_px + options.band_px; ++offset) {
      if (u - offset >= 0 && u - offset < points.cols && std::isfinite(row[u - offset][2]))
        left.push_back(row[u - offset][2]);
      if (u + offset >= 0 && u + offset < points.cols && std::isfinite(row[u + offset][2]))
        right.push_back(row[u + offset][2]);
    }
    RowDepth depth;
    depth.pixel = pixel;
    both = left;
    both.insert(both.end(), right.begin(), right.end());
    if (left.size() * 2 >= static_cast<std::size_t>(options.band_px)) depth.left = median(left);
    if (right.size() * 2 >= static_cast<std::size_t>(options.band_px)) depth.right = median(right);
    if (both.size() >= static_cast<std::size_t>(options.band_px)) depth.both = median(both);
    rows.push_back(depth);
  }

  // Which side carries the edge: compare the sides' median depths over the whole segment.
  std::vector<double> lefts, rights;
  for (const auto& r : rows) {
    if (std::isfinite(r.left)) lefts.push_back(r.left);
    if (std::isfinite(r.right)) rights.push_back(r.right);
  }
  const double left_median = median(lefts), right_median = median(rights);
  const bool has_left = std::isfinite(left_median) && lefts.size() * 4 >= rows.size();
  const bool has_right = std::isfinite(right_median) && rights.size() * 4 >= rows.size();
  if (has_left && has_right) {
    if (std::abs(left_median - right_median) > options.depth_step_m)
      out.side = left_median < right_median ? EdgeSide::Left : EdgeSide::Right;
    else
      out.side = EdgeSide::Both;
  } else if (has_left) {
    out.side = EdgeSide::Left;
  } else if (has_right) {
    out.side = EdgeSide::Right;
  } else {
    return out;
  }

  std::vector<double> used;
  for (const auto& r : rows) {
    const double z = out.side == EdgeSide::Both   ? r.both
                     : out.side == EdgeSide::Left ? r.left
                                                  : r.right;
    if (!std::isfinite(z) || z <= 0) continue;
    out.points_camera.push_back(back_project(camera, r.pixel, z));
    used.push_back(z);
  }
  out.median_depth = median(used);
  return out;
}

}  // namespace lintel::stereo
