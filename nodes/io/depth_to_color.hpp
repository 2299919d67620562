// Depth registered to the colour camera (docs/fusion.md, "RGB-D input"), shared by io.rgbd_source
// and the ROS bag/live source ros.rgbd_source. Kalman thesis 2.4: "the depth image has to be
// perfectly synchronized and aligned with the RGB image".
//   - same intrinsics and pose: the depth passes through (converted to metres);
//   - same pose only (a phone's 256x192 LiDAR depth beside its 1920x1440 colour): each colour
//     pixel takes the depth of the depth pixel its ray falls in (nearest; nothing interpolated
//     across an edge);
//   - otherwise every depth pixel is moved into the colour camera (back-project, T_color_depth,
//     project to the nearest pixel) with a z-buffer, the nearest return winning; colour pixels
//     no depth pixel lands on stay 0 (no hole filling).
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "nodes/common/image_types.hpp"

namespace lintel::io {

// Same intrinsics, image size and pose (to 1e-12).
bool same_camera(const Camera& a, const Camera& b);

class DepthToColor {
 public:
  // `scale`: metres per stored unit of CV_16UC1 depth (CV_32FC1 depth is metres already).
  DepthToColor(const Camera& depth, const Camera& color, double scale);

  // Raw depth in the depth camera (CV_16UC1, 0 = none; or CV_32FC1 metres, 0 or NaN = none)
  // -> CV_32FC1 metres in the colour camera, 0 = none.
  cv::Mat operator()(const cv::Mat& raw) const;

  const Camera& depth_camera() const { return depth_; }
  const Camera& color_camera() const { return color_; }

 private:
  cv::Mat resample(const cv::Mat& raw) const;
  cv::Mat reproject(const cv::Mat& raw) const;

  Camera depth_, color_;
  double scale_;
  bool pass_through_;
  std::vector<int> resample_;  // colour pixel -> depth pixel, when the poses coincide
  Eigen::Isometry3d T_color_depth_ = Eigen::Isometry3d::Identity();
};

}  // namespace lintel::io
