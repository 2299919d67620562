// Geometry shared by the stereo nodes (DRC stereo poster, section B): the rig checks, the Q
// reprojection of a disparity map, pinhole projection, and 3D edge lines: RANSAC fit to the
// points along a 2D edge, collinear merging, horizontal distance between two near-vertical lines.
// Points handed to the line functions are in the base frame (z up); cameras in optical frames.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "nodes/common/image_types.hpp"

namespace lintel::stereo {

// Throws graph::NodeError naming the problem: unknown or non-positive intrinsics, a camera size
// other than the image's (width x height), a baseline <= 0.
void check_rig(const StereoCamera& rig, int image_width, int image_height);

// OpenCV's Q for the rig (right camera at +baseline along the left's x), with the y row scaled
// by fx/fy so that fx != fy reprojects exactly: [X Y Z W]^T = Q [u v d 1]^T.
Eigen::Matrix4d q_matrix(const StereoCamera& rig);

// CV_32FC3 points of a CV_32F disparity map through Q; NaN where d < min_disparity (or NaN).
cv::Mat reproject(const cv::Mat& disparity, const StereoCamera& rig, double min_disparity);

// A 3D line: point + t·direction (unit, direction.z() >= 0), the extent [t_min, t_max] of its
// support, and the support (inlier) points themselves.
struct Line3D {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  double t_min = 0, t_max = 0;
  std::vector<Eigen::Vector3d> support;
  int samples = 0;  // points the fit was given (inliers + outliers)

  Eigen::Vector3d at(double t) const { return point + t * direction; }
  Eigen::Vector3d bottom() const { return at(t_min); }
  Eigen::Vector3d top() const { return at(t_max); }
  double length() const { return t_max - t_min; }
  // The point of the line at height z (the line must not be horizontal).
  Eigen::Vector3d at_height(double z) const;
};

struct LineFitOptions {
  int iterations = 100;
  double inlier_m = 0.02;  // point-to-line distance of an inlier
  int min_inliers = 10;
  double min_inlier_ratio = 0.5;  // of the points given
  std::uint32_t seed = 1;         // RANSAC samples are deterministic for a seed
};

// Least-squares line (centroid + principal axis) through `points`, extent from their projection.
Line3D fit_line_least_squares(std::vector<Eigen::Vector3d> points, int samples);

// RANSAC: two-point hypotheses, the one with most inliers refined by least squares on its
// inliers. nullopt when fewer than min_inliers or min_inlier_ratio of the points agree.
std::optional<Line3D> fit_line_ransac(const std::vector<Eigen::Vector3d>& points,
                                      const LineFitOptions& options);

// Angle between the line and the vertical (rad).
double tilt_from_vertical(const Line3D& line);

// Horizontal (xy) distance between two near-vertical lines at height z.
double horizontal_distance(const Line3D& a, const Line3D& b, double z);

// Merges lines that are the same physical edge seen in pieces (poster: "club the door line
// pairs that are the same ... using the line coefficients"): direction within max_angle_rad
// and horizontal distance within max_distance_m at the height between them, compared with the
// group's refitted line (greedy, best-supported line first; no chaining). Merged lines are
// refitted by least squares on the pooled support. `members[i]` lists the input indices that
// went into output line i (ascending); groups come in order of their best-supported line.
std::vector<Line3D> merge_collinear(const std::vector<Line3D>& lines, double max_angle_rad,
                                    double max_distance_m, std::vector<std::vector<int>>* members);

// The point on `line` closest to the ray origin + s·dir (s >= 0).
Eigen::Vector3d closest_point_to_ray(const Line3D& line, const Eigen::Vector3d& origin,
                                     const Eigen::Vector3d& dir);

// Diagonal validation (poster: "get diagonal points in the 3D space, validate their
// existence"): samples along both diagonals of the quad (base frame, corners in order
// bottom-left, bottom-right, top-right, top-left) projected into the camera; a sample is
// consistent when the measured point at its pixel (3x3 neighbourhood, any valid) lies within
// tolerance of the quad's plane along the viewing ray, the tolerance growing with depth² like
// stereo depth error: tolerance_m · max(1, z²).
struct DiagonalCheck {
  int samples = 0;     // diagonal samples drawn
  int in_view = 0;     // of them inside the image
  int consistent = 0;  // of them with a measured point on the door plane
  double fraction() const { return in_view > 0 ? static_cast<double>(consistent) / in_view : 0.0; }
};
DiagonalCheck check_diagonals(const std::array<Eigen::Vector3d, 4>& quad_base,
                              const cv::Mat& points_camera, const Camera& camera,
                              double tolerance_m, int samples_per_diagonal);

}  // namespace lintel::stereo
