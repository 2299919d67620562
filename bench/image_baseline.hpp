// The straightforward OpenCV script of the DRC poster's 2D stage (section A), the baseline the
// image benchmarks (bench_image.cpp, bench_image_doors.cpp) time the lintel nodes against in
// the same process.
#pragma once

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace lintel::bench {

// The same steps written the obvious way, with the same filter parameters as the nodes'
// defaults: vertical = within 10 deg of vertical and >= 0.2 x height, pairs >= 0.08 x width
// apart that overlap in y, box = their union, no top edge, scores, merging or NMS.
inline std::vector<cv::Rect> opencv_baseline(const cv::Mat& bgr) {
  cv::Mat grey, equalized, smooth, edges;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::equalizeHist(grey, equalized);
  cv::bilateralFilter(equalized, smooth, 5, 40, 3);
  cv::Canny(smooth, edges, 50, 150);
  std::vector<cv::Vec4i> lines;
  cv::HoughLinesP(edges, lines, 1, CV_PI / 180, 30, 15, 5);
  std::vector<cv::Vec4i> vertical;
  for (const cv::Vec4i& l : lines) {
    const double dx = std::abs(l[2] - l[0]), dy = std::abs(l[3] - l[1]);
    if (std::atan2(dx, dy) <= 10 * CV_PI / 180 && std::hypot(dx, dy) >= 0.2 * bgr.rows)
      vertical.push_back(l);
  }
  std::vector<cv::Rect> doors;
  for (std::size_t i = 0; i < vertical.size(); ++i) {
    for (std::size_t j = 0; j < vertical.size(); ++j) {
      const cv::Vec4i &l = vertical[i], &r = vertical[j];
      if ((r[0] + r[2]) - (l[0] + l[2]) < 2 * 0.08 * bgr.cols) continue;
      const int top = std::max(std::min(l[1], l[3]), std::min(r[1], r[3]));
      const int bottom = std::min(std::max(l[1], l[3]), std::max(r[1], r[3]));
      if (bottom <= top) continue;
      doors.emplace_back(cv::Point(std::min(l[0], l[2]), std::min({l[1], l[3], r[1], r[3]})),
                         cv::Point(std::max(r[0], r[2]), std::max({l[1], l[3], r[1], r[3]})));
    }
  }
  return doors;
}

}  // namespace lintel::bench
