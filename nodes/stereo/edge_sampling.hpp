// 3D points along a 2D image edge from a reprojected disparity map (DRC stereo poster,
// section B: "find the corresponding line equations in 3D from the 2D lines").
//
// Door edges are depth edges (a leaf in its frame, an ajar leaf in front of the room behind):
// the pixels right on the edge mix both surfaces and SGBM fattens the nearer one. So depth is
// read in a thin band on each side of the edge, per sampled row (median of the band), and the
// edge pixel itself is back-projected at that depth. When the two sides' median depths differ
// by more than depth_step_m, only the nearer side is used (the occluding contour belongs to
// the nearer surface); otherwise both sides are pooled (a flush edge: leaf and casing).
#pragma once

#include <vector>

#include "nodes/common/image_types.hpp"

namespace lintel::stereo {

struct EdgeSamplingOptions {
  int band_px = 4;             // band width on each side of the edge
  int gap_px = 1;              // pixels skipped next to the edge before the band starts
  double step_px = 2.0;        // distance between sampled points along the edge
  double depth_step_m = 0.05;  // side depths differing by more: nearer side only
};

enum class EdgeSide { None, Both, Left, Right };

struct EdgeSamples {
  std::vector<Eigen::Vector3d> points_camera;  // optical frame, m
  EdgeSide side = EdgeSide::None;
  double median_depth = 0;  // m, of the points used
};

EdgeSamples sample_edge(const Segment2D& segment, const cv::Mat& points, const Camera& camera,
                        const EdgeSamplingOptions& options);

}  // namespace lintel::stereo
