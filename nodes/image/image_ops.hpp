// The functions behind the image family's nodes (DRC poster, section A "Feature extraction in
// 2D"): each node in nodes/image/ is a thin wrapper around one of these, so tests and
// bench/bench_image.cpp can call the same code without a graph. Each is defined in the .cpp
// of its node. All of them throw graph::NodeError on bad input (empty image, wrong type).
#pragma once

#include <opencv2/core/mat.hpp>
#include <string>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::image {

// An 8-bit grey view of `image` (CV_8UC1 as it is, CV_8UC3 BGR / CV_8UC4 BGRA converted).
// `what` names the input in error messages.
cv::Mat to_grey(const cv::Mat& image, const std::string& what);

// --- image.resize (working resolution) and image.map_to_input ----------------------------
struct ResizeParams {
  int long_side_px = 640;  // working size of the longer side; 0 = keep the input size
  bool upscale = true;     // enlarge smaller images to the working size too
};
// The size the chain runs at: `input` scaled (aspect kept, sides rounded) so its longer side is
// long_side_px; `input` itself when long_side_px is 0, or when it is smaller and !upscale.
cv::Size working_size(cv::Size input, const ResizeParams& params);
// `image` at `size`: cv::INTER_AREA when shrinking (every input pixel contributes, no aliasing),
// cv::INTER_LINEAR when enlarging, the same matrix when the size is already right.
cv::Mat resize_to(const cv::Mat& image, cv::Size size);
// `camera` (intrinsics for an image of `from` pixels) for the image resized to `to`, with
// OpenCV's pixel-centre convention: fx' = fx to/from, cx' = (cx + 0.5) to/from - 0.5 (per axis).
// Distortion coefficients act on normalised coordinates and stay; the pose stays.
Camera scale_camera(const Camera& camera, cv::Size from, cv::Size to);
// A pixel position in an image of `from` pixels, in an image of `to` pixels (same convention).
Eigen::Vector2d map_point(const Eigen::Vector2d& p, cv::Size from, cv::Size to);
Segment2D map_segment(const Segment2D& s, cv::Size from, cv::Size to);
// Corners mapped, then clamped to the `to` image [0, width] x [0, height]; class and score kept.
Box map_box(const Box& box, cv::Size from, cv::Size to);

// --- image.equalize -----------------------------------------------------------------------
enum class EqualizeMethod { Global, Clahe, None };
struct EqualizeParams {
  EqualizeMethod method = EqualizeMethod::Clahe;
  double clip_limit = 2.0;  // CLAHE contrast limit (OpenCV units: multiples of the mean bin)
  int tile_grid = 8;        // CLAHE tiles per side
};
cv::Mat equalize(const cv::Mat& image, const EqualizeParams& params);

// --- image.bilateral ----------------------------------------------------------------------
struct BilateralParams {
  int diameter_px = 5;
  double sigma_color = 40;    // grey levels
  double sigma_space_px = 3;  // px
};
cv::Mat bilateral(const cv::Mat& image, const BilateralParams& params);

// --- image.canny --------------------------------------------------------------------------
struct CannyParams {
  bool automatic = true;      // thresholds from the median gradient magnitude
  double low_threshold = 50;  // fixed mode, OpenCV Canny units (Sobel response)
  double high_threshold = 150;
  double auto_high_factor = 4;  // automatic: high = factor * median |gradient| ...
  double auto_min_contrast =
      12;                       // ... but at least the response to a step of this many grey levels
  double auto_low_ratio = 0.4;  // automatic: low = ratio * high
  int aperture = 3;             // Sobel aperture: 3, 5 or 7
  bool l2_gradient = false;
};
struct CannyThresholds {
  double low = 0, high = 0;
};
// The thresholds Canny uses on `grey` (the fixed ones, or the automatic ones).
CannyThresholds canny_thresholds(const cv::Mat& grey, const CannyParams& params);
cv::Mat canny(const cv::Mat& image, const CannyParams& params);

// --- image.hough_lines --------------------------------------------------------------------
enum class LineMethod { Hough, Lsd };
struct HoughParams {
  LineMethod method = LineMethod::Hough;  // cv::HoughLinesP on the edges, or LSD on the image
  double rho_px = 1;
  double theta_deg = 1;
  int votes = 20;
  double max_gap_px = 5;
  double min_length_px = 15;
  double min_length_frac = 0.03;  // of the image height; the larger of the two applies
  double vertical_tolerance_deg = 10;
  double min_vertical_length_px = 20;
  double min_vertical_length_frac = 0.2;  // of the image height; the larger applies
  double horizontal_tolerance_deg = 20;
  bool merge = true;             // merge collinear fragments of one edge
  double merge_distance_px = 3;  // lateral distance between fragments of one edge
  double merge_gap_frac = 0.1;   // gap along the edge, fraction of the image height
  bool extend = true;            // extend segment ends along their line on the edge map
};
struct HoughResult {
  Segments2D segments;    // every Hough segment as found (a, b as OpenCV returns them)
  Segments2D vertical;    // near-vertical, merged, long enough; a = upper end
  Segments2D horizontal;  // near-horizontal, merged; a = left end
};
// `grey`: the image the edges come from (any type to_grey takes); needed by LineMethod::Lsd only.
HoughResult hough_lines(const cv::Mat& edges, const HoughParams& params,
                        const cv::Mat& grey = cv::Mat());

// Merges fragments of the same straight edge among near-vertical segments (`vertical` true,
// a = upper end on return) or near-horizontal ones (a = left end): fragments within
// `distance_px` of each other's line whose gap along the edge is at most `gap_px`.
Segments2D merge_collinear(const Segments2D& segments, bool vertical, double distance_px,
                           double gap_px);

// --- image.door_pairs ---------------------------------------------------------------------
struct DoorPairParams {
  double min_gap_px = 20;         // horizontal distance between the two edges ...
  double min_gap_frac = 0.08;     // ... and as a fraction of the image width; larger applies
  double min_overlap_frac = 0.5;  // y overlap of the edges / the shorter edge
  double min_aspect = 0.15;       // box width / height
  double max_aspect = 1.2;
  double door_aspect = 0.45;         // a 0.9 x 2.0 m door seen straight on
  double top_tolerance_frac = 0.06;  // top edge within this fraction of the door height
  double min_top_coverage = 0.5;     // horizontal edges must span this much of the gap
  double nms_iou = 0.4;
  double min_score = 0.5;
  int max_candidates = 3;
  double fuse_iou = 1;           // < 1: a kept candidate is the mean of the pairs overlapping it
                                 // more than this (weighted by overlap and score; 1: no mean)
  bool rank_by_support = false;  // rank by the summed weight of those pairs, not the own score
};
struct DoorPairResult {
  DoorCandidates2D candidates;  // best first
  Boxes boxes;                  // one per candidate, class "door"
};
// `width`, `height`: the image size (the boxes are clamped to it).
DoorPairResult door_pairs(const Segments2D& vertical, const Segments2D& horizontal, int width,
                          int height, const DoorPairParams& params);

}  // namespace lintel::image
