// Door-candidate preprocessing of Rusu et al. 2009, section IV / Algorithm 1 lines 1-4:
// one voxel pass (P_d), normals of P_d from the full-resolution neighbourhood, oriented
// towards the viewpoint (eq. 1), the subset P_Z with normals perpendicular to Z, and its
// Euclidean clusters. PCL-free; the implementation uses a voxel hash instead of an octree
// and kd-tree (the same neighbourhoods, one pass, see surface.cpp).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/laser/scan.hpp"

namespace lintel::laser {

struct SurfaceParams {
  double leaf_m = 0.03;                // voxel edge of P_d
  double vertical_tolerance_deg = 20;  // |angle(n, horizontal)| allowed for P_Z
  int min_neighbourhood_points = 6;    // fewer full-resolution neighbours: no normal
};

// P_Z: voxel centroids whose normal (from the full-resolution points of the 3x3x3 voxel
// neighbourhood, i.e. a cube of 3 leaf_m) is within vertical_tolerance_deg of horizontal.
struct SurfacePoints {
  std::vector<Eigen::Vector3f> points;
  std::vector<Eigen::Vector3f> normals;  // unit, n . (v - p) > 0 (eq. 1)
};

SurfacePoints vertical_surface_points(const Scan& scan, const SurfaceParams& params);

// Euclidean clusters (region growing with distance <= tolerance_m), largest first;
// clusters smaller than min_points are dropped. Grid-hashed, so O(n) for bounded density.
std::vector<std::vector<int>> euclidean_clusters(const std::vector<Eigen::Vector3f>& points,
                                                 double tolerance_m, int min_points);

// Normal of a least-squares plane through the points (unit, smallest-eigenvalue
// eigenvector) and the surface curvature of eq. (2), lambda0 / (lambda0 + lambda1 + lambda2).
struct PlaneMoments {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double curvature = 0;
};
PlaneMoments plane_moments(const Eigen::Matrix3d& covariance);

}  // namespace lintel::laser
