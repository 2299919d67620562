// The steps of image.handle_grow (DRC poster, section D), exposed for tests and benchmarks.
#pragma once

#include <optional>
#include <string>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::image {

struct HandleOptions {
  std::string hinge_side = "unknown";  // left | right | unknown, as seen in the image
  double sigma_k = 1.0;
  double min_sigma = 6.0;
  double band_bottom_frac = 0.3, band_top_frac = 0.7;
  double latch_inner_frac = 0.4;
  double edge_margin_frac = 0.03;
  double min_area_frac = 0.0005, max_area_frac = 0.03;
};

// A blob that is not door surface, in image pixels.
struct HandleBlob {
  cv::Rect box;
  cv::Point2d centroid;
  int area = 0;
  double score = 0;       // colour contrast to the door, |blob mean - μ| / (3 σ), capped at 1
  cv::Mat mask;           // CV_8UC1 of box's size: the blob's pixels
  bool on_right = false;  // latch on the image's right side
};

// The handle blob of one candidate, or nullopt (no door surface, no blob of handle size).
std::optional<HandleBlob> find_handle_blob(const cv::Mat& image, const DoorCandidate2D& door,
                                           const HandleOptions& options);

// The blob's 3D position in the base frame: the camera ray through its box centre, at the
// median depth of the stereo points on it (with `door`: those 1-12 cm in front of the leaf),
// or, without such points, where the ray meets the door's plane. `points` may be empty;
// `door` may be null (then only stereo points can place it).
std::optional<Eigen::Vector3d> handle_position(const HandleBlob& blob, const cv::Mat& points,
                                               const Camera& camera, const Door* door);

// Lever (blob wider than tall): horizontal along the door; knob: the door normal.
Eigen::Vector3d handle_axis(const HandleBlob& blob, const Door* door);

}  // namespace lintel::image
