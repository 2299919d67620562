// Doorway test of a stripe gap and the wall loop (wheelchair paper, section III "Doorway
// Detection", Algorithm 1 lines 1-4, 19-36, and the last paragraph of section III).
// A gap of width [τ_wmin, τ_wmax] becomes a doorway when three volumes are (nearly) empty:
//  1. the paper's rectangle in the wall plane between the gap's ends, floor to h_d (line 22),
//     kept side_margin_m inside the ends: seen obliquely, a jamb's edge points spread along the
//     wall by the axial noise (Kinect σ ≈ 2 cm at 3.5 m, 60° off the normal: ~2 cm along it);
//  2. the paper's proposed extension for partly open doors: the same rectangle extended
//     clearance_depth_m behind the wall, kept side_margin_m inside the jambs so that a leaf
//     opened fully against its jamb does not count;
//  3. (departure) the wedge between the sensor and the opening: a gap that is only the
//     shadow of something in front of the wall (an open leaf in front of the room's back wall,
//     the front wall between two openings) has points there; a real opening does not.
// Departures: the rectangle starts at min_height_m, not 0, because floor points near the wall
// fall inside the wall band; walls are removed until fewer than α·|P| fit points remain or
// max_walls were tried, and a wall takes the fit points within removal_distance_m with it.
#include <algorithm>
#include <cmath>

#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

OpeningCounts count_opening(const std::vector<Eigen::Vector3f>& points, const WallPlane& wall,
                            double left_u, double right_u, const Eigen::Vector2d& viewpoint,
                            const DoorwayParams& params) {
  OpeningCounts counts;
  const double band = params.wall_distance_m;
  const double inner_lo = left_u + params.side_margin_m, inner_hi = right_u - params.side_margin_m;
  // Wedge from the sensor to the inner part of the opening (floor points of its sides).
  const Eigen::Vector2d a = wall.floor_point(inner_lo).head<2>() - viewpoint;
  const Eigen::Vector2d b = wall.floor_point(inner_hi).head<2>() - viewpoint;
  const double orientation = cross(a, b) >= 0 ? 1.0 : -1.0;
  const bool wedge = params.check_line_of_sight && inner_hi > inner_lo &&
                     wall.normal.dot(viewpoint) + wall.offset > band;
  for (const Eigen::Vector3f& p : points) {
    if (p.z() < params.min_height_m || p.z() > params.door_height_m) continue;
    const double d = wall.distance(p);
    if (std::abs(d) <= band) {
      const double u = wall.along(p);
      counts.in_rectangle += u > inner_lo && u < inner_hi;
    } else if (d < -band) {
      if (params.clearance_depth_m <= 0 || d < -band - params.clearance_depth_m) continue;
      const double u = wall.along(p);
      counts.behind += u >= inner_lo && u <= inner_hi;
    } else if (wedge) {
      const Eigen::Vector2d v = p.head<2>().cast<double>() - viewpoint;
      counts.line_of_sight += orientation * cross(a, v) > 0 && orientation * cross(v, b) > 0;
    }
  }
  return counts;
}

Doorway make_doorway(const WallPlane& wall, const StripeGap& gap, const OpeningCounts& counts) {
  Doorway doorway;
  doorway.center = wall.floor_point(0.5 * (gap.left_u + gap.right_u));
  doorway.normal = Eigen::Vector3d(wall.normal.x(), wall.normal.y(), 0.0);
  doorway.width = gap.width();
  // 1 when the opening is empty, lower with every point tolerated as noise.
  doorway.score = 1.0 / (1.0 + counts.in_rectangle + counts.behind + counts.line_of_sight);
  return doorway;
}

void suppress_duplicates(Doorways& doorways, double radius_m) {
  std::stable_sort(doorways.begin(), doorways.end(),
                   [](const Doorway& a, const Doorway& b) { return a.score > b.score; });
  Doorways kept;
  for (const Doorway& d : doorways) {
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Doorway& k) {
      return (k.center - d.center).head<2>().norm() < radius_m;
    });
    if (!duplicate) kept.push_back(d);
  }
  doorways.swap(kept);
}

Doorways detect_doorways(const std::vector<Eigen::Vector3f>& points,
                         const std::vector<int>& fit_points, const Eigen::Vector2d& viewpoint,
                         const DoorwayParams& params) {
  Doorways doorways;
  std::vector<int> remaining = fit_points;
  const double stop_below = params.alpha * static_cast<double>(fit_points.size());  // N_P, line 2
  std::vector<int> inliers;
  for (int wall_index = 0; wall_index < params.max_walls; ++wall_index) {
    if (static_cast<double>(remaining.size()) <= stop_below) break;  // line 3
    auto wall = fit_vertical_wall(points, remaining, params.wall_distance_m,
                                  params.ransac_iterations, params.min_wall_points,
                                  params.seed + static_cast<std::uint32_t>(wall_index), inliers);
    if (!wall) break;
    face_towards(*wall, viewpoint);
    const WallScan scan = scan_wall(points, *wall, params);
    std::vector<StripeGap> gaps = find_gaps_sweep(scan.stripe, params.delta_m, scan.u_min,
                                                  scan.u_max, params.min_stripe_points);
    if (params.end_gaps) {
      const std::vector<StripeGap> ends = find_end_gaps(scan, params);
      gaps.insert(gaps.end(), ends.begin(), ends.end());
    }
    for (const StripeGap& gap : gaps) {
      const double width = gap.width();
      if (width < params.min_width_m || width > params.max_width_m) continue;  // line 19
      const OpeningCounts counts =
          count_opening(points, *wall, gap.left_u, gap.right_u, viewpoint, params);
      if (counts.accepted(params.max_opening_points))
        doorways.push_back(make_doorway(*wall, gap, counts));
    }
    // Line 34: P <- P \ P_s, the points near the wall. Departure: "near" is removal_distance_m,
    // wider than the inlier band, so a distant wall whose noise exceeds the band (Kinect σ = 8 cm
    // at 6.8 m) goes in one piece instead of being found again and again.
    std::vector<int> rest;
    rest.reserve(remaining.size());
    const double removal = std::max(params.removal_distance_m, params.wall_distance_m);
    for (const int i : remaining)
      if (std::abs(wall->distance(points[static_cast<std::size_t>(i)])) > removal)
        rest.push_back(i);
    remaining.swap(rest);
  }
  // Two gaps closer than this are one opening seen in two nearly coincident planes (wall and
  // casing face); 0.3 m is a third of the narrowest accepted doorway.
  suppress_duplicates(doorways, 0.3);
  return doorways;
}

}  // namespace lintel::doorway
