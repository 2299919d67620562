// Open-doorway detection steps (Derry & Argall, "Automated Doorway Detection for Assistive
// Shared-Control Wheelchairs", section III, Algorithm 1) as plain functions on points in the
// base frame (x forward, y left, z up, floor at z = 0). PCL-free: the node (detect.cpp) and the
// PCL baseline (pcl_baseline.cpp) convert clouds into these arrays.
//
// Wall coordinates: a vertical wall is the line n·(x, y) + c = 0 with a unit horizontal normal
// n pointing towards the sensor; u = t·(x, y) with t = (-n_y, n_x) runs along the wall and
// d = n·(x, y) + c is the signed distance from it (> 0 on the sensor side).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "nodes/common/results.hpp"

namespace lintel::doorway {

struct DoorwayParams {
  double stripe_height_m = 1.0;     // h_s (paper: 1 m)
  double delta_m = 0.02;            // δ, sphere radius and stripe half height (paper: 0.02 m)
  int min_stripe_points = 5;        // a δ-sphere with fewer stripe points is empty (paper: 1)
  double door_height_m = 1.95;      // h_d, top of the empty rectangle (paper: 2.13 m)
  double min_height_m = 0.1;        // floor margin: points below are ignored
  double min_width_m = 0.82;        // τ_wmin (paper: 0.82 m, ADA)
  double max_width_m = 1.64;        // τ_wmax (paper: 1.64 m)
  double alpha = 0.05;              // stop when fewer than α·|P| fit points remain (paper: 0.4)
  double wall_distance_m = 0.04;    // RANSAC inlier band half width
  double removal_distance_m = 0.1;  // fit points this close to a found wall are removed with it
  int max_walls = 8;                // walls tried per frame
  int min_wall_points = 150;        // fit points a wall needs (on the fit subsample)
  int ransac_iterations = 200;      // 2-point vertical-plane hypotheses per wall
  int max_opening_points = 10;      // points tolerated inside an opening (sensor noise)
  double clearance_depth_m = 0.3;   // extended volume behind the wall (partly open doors); 0 = off
  double side_margin_m = 0.1;       // the extended volume stays this far inside the jambs
  bool check_line_of_sight = true;  // reject gaps that are shadows of something in front
  bool end_gaps = true;             // also try gaps at the stripe's ends (find_end_gaps)
  std::uint32_t seed = 1;           // RANSAC seed (same seed, same cloud -> same result)
};

// A vertical wall n·(x, y) + c = 0, n unit, horizontal, towards the sensor.
struct WallPlane {
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double offset = 0;  // c
  double distance(const Eigen::Vector3f& p) const {
    return normal.x() * p.x() + normal.y() * p.y() + offset;
  }
  double along(const Eigen::Vector3f& p) const { return -normal.y() * p.x() + normal.x() * p.y(); }
  // The floor point (z = 0) of the wall at coordinate u.
  Eigen::Vector3d floor_point(double u) const {
    const Eigen::Vector2d xy = -offset * normal + u * Eigen::Vector2d(-normal.y(), normal.x());
    return {xy.x(), xy.y(), 0.0};
  }
};

// A stripe point in wall coordinates: u along the wall, dz = z - h_s.
struct StripePoint {
  double u = 0;
  double dz = 0;
};

// Centres of empty δ-spheres form the open interval (empty_begin, empty_end); the stripe
// points bounding it are at left_u and right_u (left_u <= empty_begin, right_u >= empty_end).
struct StripeGap {
  double empty_begin = 0;
  double empty_end = 0;
  double left_u = 0;
  double right_u = 0;
  double width() const { return right_u - left_u; }
};

// Algorithm 1 line 4: dominant vertical plane among points[candidates] by RANSAC on 2-point
// hypotheses in the xy projection, refined by a least-squares line through the inliers.
// Returns nullopt when no hypothesis has min_inliers inliers. `inliers` gets the indices.
std::optional<WallPlane> fit_vertical_wall(const std::vector<Eigen::Vector3f>& points,
                                           const std::vector<int>& candidates, double band_m,
                                           int iterations, int min_inliers, std::uint32_t seed,
                                           std::vector<int>& inliers);

// Orients the wall normal towards `viewpoint` (x, y).
void face_towards(WallPlane& wall, const Eigen::Vector2d& viewpoint);

// Algorithm 1 lines 5-8: wall points (|d| <= band) and their stripe (|z - h_s| <= δ).
struct WallScan {
  std::vector<StripePoint> stripe;
  std::vector<double> opening_u;  // u of wall points at the opening's heights [min_h, h_d]
  double u_min = 0, u_max = 0;    // extent of the wall points along the wall
  int wall_points = 0;
};
WallScan scan_wall(const std::vector<Eigen::Vector3f>& points, const WallPlane& wall,
                   const DoorwayParams& params);

// Algorithm 1 lines 9-33 as a sorted 1-D sweep: point i covers sphere centres within
// r_i = sqrt(δ² - dz_i²) of u_i; the gaps are the stretches of [u_begin, u_end] covered by
// fewer than min_points points (the paper: none), with covered stretches on both sides.
// Exact, O(n log n).
std::vector<StripeGap> find_gaps_sweep(std::vector<StripePoint> stripe, double delta_m,
                                       double u_begin, double u_end, int min_points = 1);

// The paper's march, for reference and tests: a δ-sphere stepped by `step_m` from u_begin to
// u_end, counting stripe points in it (Algorithm 1 lines 12-18; occupied from min_points).
// Gap = (first empty centre, first occupied centre after it); left_u / right_u are the
// outermost points of the last occupied sphere before and the first after.
std::vector<StripeGap> find_gaps_sphere_march(const std::vector<StripePoint>& stripe,
                                              double delta_m, double step_m, double u_begin,
                                              double u_end, int min_points = 1);

// Departure: a gap at an end of the stripe, closed by the wall seen at other heights of the
// opening (scan.opening_u): the stripe ends (the far jamb leaves the view at
// stripe height) but at least min_stripe_points wall points within 2δ of each other lie
// beyond. Opening tests still apply: wall points anywhere in between reject it.
std::vector<StripeGap> find_end_gaps(const WallScan& scan, const DoorwayParams& params);

// Lines 19-27 and the end of section III: what is inside a candidate opening [left_u, right_u].
struct OpeningCounts {
  int in_rectangle = 0;   // wall points (|d| <= band) in the rectangle up to h_d (line 22)
  int behind = 0;         // points up to clearance_depth_m behind the wall (partly open door)
  int line_of_sight = 0;  // points between the sensor and the opening (gap is a shadow)
  bool accepted(int max_points) const {
    return in_rectangle <= max_points && behind <= max_points && line_of_sight <= max_points;
  }
};
OpeningCounts count_opening(const std::vector<Eigen::Vector3f>& points, const WallPlane& wall,
                            double left_u, double right_u, const Eigen::Vector2d& viewpoint,
                            const DoorwayParams& params);

// The doorway of an accepted gap: centre on the floor, normal towards the sensor, width.
Doorway make_doorway(const WallPlane& wall, const StripeGap& gap, const OpeningCounts& counts);

// Drops doorways whose centres are within `radius_m` of a better-scored one.
void suppress_duplicates(Doorways& doorways, double radius_m);

// The whole of Algorithm 1. `points` are finite base-frame points with z >= min_height_m;
// `fit_points` indexes the subsample the walls are fitted on; `viewpoint` is the sensor (x, y).
Doorways detect_doorways(const std::vector<Eigen::Vector3f>& points,
                         const std::vector<int>& fit_points, const Eigen::Vector2d& viewpoint,
                         const DoorwayParams& params);

}  // namespace lintel::doorway
