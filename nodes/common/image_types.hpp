// Image-side data that travels between lintel nodes (image/, stereo/, io image sources and the
// overlay sink), and their port-type tags. Images are OpenCV matrices; geometry is Eigen.
//
// Pixel convention: OpenCV's, pixel centres at integer coordinates, x right, y down. Camera
// optical frame: z forward, x right, y down (docs/formats.md).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "graph/types.hpp"

namespace lintel {

// One image: 8-bit BGR (CV_8UC3) or 8-bit grey (CV_8UC1) unless a node documents otherwise.
// Sources never hand out a shared buffer twice: nodes may rely on `mat` not changing.
struct Image {
  cv::Mat mat;
};

// A depth image: CV_32FC1, metres along the camera's optical z axis, 0 or NaN = no return.
// Sources register it to the colour camera when a dataset has both (docs/fusion.md), so a
// colour pixel and the depth pixel at the same (u, v) see the same ray.
struct Depth {
  cv::Mat metres;
};

// A pinhole camera: intrinsics in pixels, image size, OpenCV distortion (k1 k2 p1 p2 [k3 ...],
// empty = none) and where the camera sits on the robot. `known` is false for a bare photo,
// whose intrinsics nobody gave (2D-only nodes work without them; 3D nodes refuse it).
struct Camera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
  std::vector<double> distortion;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();
  bool known = false;
};

// Pinhole projection with `camera`'s intrinsics (no distortion: images are undistorted or
// rectified by the sources). Pixel of a camera-frame point; nullopt when behind the camera
// (z <= 1 mm).
std::optional<Eigen::Vector2d> project(const Camera& camera, const Eigen::Vector3d& p_camera);

// The camera-frame point at depth z along the ray through pixel (u, v).
Eigen::Vector3d back_project(const Camera& camera, const Eigen::Vector2d& pixel, double z);

// A rectified stereo rig: the left camera (its intrinsics hold for both images after
// rectification) and the baseline, the right camera sitting at +baseline along the left's x.
struct StereoCamera {
  Camera left;
  double baseline = 0;  // m, > 0
};

// A 2D line segment in pixels. For near-vertical segments `a` is the upper end (smaller y).
struct Segment2D {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();

  double length() const { return (b - a).norm(); }
};
using Segments2D = std::vector<Segment2D>;

// A door candidate in the image (DRC poster, 2D stage): two near-vertical edges, left and
// right in the image, and the horizontal edge joining their tops when one was found.
struct DoorCandidate2D {
  Segment2D left, right;
  std::optional<Segment2D> top;
  double score = 0;  // node-documented scale, higher is better
};
using DoorCandidates2D = std::vector<DoorCandidate2D>;

// A disparity map of the left image: CV_32F pixels, `disparity <= 0` or NaN = no match.
// `points` (optional, CV_32FC3 of the same size, left optical frame, metres, NaN = none) is
// filled by nodes that reproject.
struct Disparity {
  cv::Mat disparity;
  cv::Mat points;
};

}  // namespace lintel

LINTEL_DECLARE_PORT_TYPE(lintel::Image);
LINTEL_DECLARE_PORT_TYPE(lintel::Depth);
LINTEL_DECLARE_PORT_TYPE(lintel::Camera);
LINTEL_DECLARE_PORT_TYPE(lintel::StereoCamera);
LINTEL_DECLARE_PORT_TYPE(lintel::Segments2D);
LINTEL_DECLARE_PORT_TYPE(lintel::DoorCandidates2D);
LINTEL_DECLARE_PORT_TYPE(lintel::Disparity);
