// Handle detection (Rusu et al. 2009, section V, Algorithm 2): P_s = points within h_d of a
// door plane, inside its bounds and in the ADA handle height band; curvature (eq. 2) and
// intensity distributions; for each, the Chebyshev sweep alpha = 0 .. alpha_max and the
// alpha whose outside-count is nearest the trimean of the counts (independently per
// channel); P_f = P_c n P_h (eq. 3); Euclidean clusters of P_f; the best horizontal line
// along the door axis on the points projected on the door plane. PCL-free header.
// Departure: without intensity (depth cameras, or a laser that reports none) the second
// channel is the offset from the door plane (a handle stands 4-8 cm proud of its leaf), and a
// cluster whose line inliers lie within min_standoff_m of the leaf is no handle (noise).
// Speed: mu_c, sigma_c and the curvature cut come from an even subsample of P_s (at most
// max_curvature_samples points) and curvature is evaluated only on P_h, since only P_c n P_h
// is used; on a dense scan this saves most radius searches of eq. (2).
#pragma once

#include <optional>
#include <vector>

#include "nodes/common/results.hpp"
#include "nodes/laser/scan.hpp"

namespace lintel::laser {

struct HandleParams {
  double h_d = 0.1;                  // max distance of a handle from its door plane (ADA)
  double min_z = 0.75, max_z = 1.3;  // ADA handle band 0.86-1.22 m with 11 cm margin
  double edge_margin_m = 0.03;       // ignore the leaf's outer 3 cm (casing, gap edges)
  double curvature_radius_m = 0.1;   // eq. (2): spans handle and leaf (standoff 4-8 cm)
  double alpha_max = 7;              // Chebyshev: >= 98% of values within 7 sigma
  double alpha_step = 0.1;
  double cluster_tolerance_m = 0.04;
  int min_handle_points = 5;         // the paper rejects a 3-hit handle (Fig. 12)
  double line_tolerance_m = 0.015;   // horizontal line inlier distance (vertical)
  double min_standoff_m = 0.025;     // a graspable handle stands this far off its leaf
  int max_curvature_samples = 1500;  // P_s points the curvature statistics are taken from
};

// Result of the Chebyshev sweep over one distribution.
struct ChebyshevCut {
  double mean = 0, sigma = 0;
  double trimean = 0;         // of the outside-counts N_i
  double alpha = 0;           // the alpha_i with N_i nearest the trimean
  std::vector<int> counts;    // N_i for alpha_i = i * alpha_step
  std::vector<char> outside;  // per value: outside mean +- alpha * sigma
};
ChebyshevCut chebyshev_cut(const std::vector<double>& values, double alpha_max, double alpha_step);

// Tukey's trimean (Q1 + 2 Q2 + Q3) / 4 (quartiles by linear interpolation); 0 when empty.
double trimean(std::vector<double> values);

// Indices of P_s for one door.
std::vector<int> handle_search_points(const Scan& scan, const Door& door,
                                      const HandleParams& params);

// Eq. (2) at subset[queries[q]] for each q, from its neighbours within radius_m in `subset`.
std::vector<double> surface_curvatures(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<int>& subset,
                                       const std::vector<int>& queries, double radius_m);

struct HandleResult {
  Handle handle;
  bool used_intensity = false;
  int candidate_points = 0;  // |P_f|
  int line_inliers = 0;
};
// The handle of one door, or nothing. Intensity first; when the scan has none, or no handle
// stands out in it (a metal lever on a white leaf reflects as much as the leaf), the plane
// offset replaces it. Handle::score = 0.5 + 0.5 q with intensity and 0.5 q with curvature +
// plane offset, q = inliers / (inliers + 10): score < 0.5 says intensity was not used.
std::optional<HandleResult> detect_handle(const Scan& scan, const Door& door,
                                          const HandleParams& params);

}  // namespace lintel::laser
