// Wall stripe and gap scan (wheelchair paper, section III "Stripe Scan", Algorithm 1 lines
// 5-18). The paper marches a δ-sphere along the wall stripe with an octree radius search at
// every step; find_gaps_sweep computes the same gaps exactly from the sorted coverage
// intervals of the stripe points (a centre is empty iff no point is within δ), and
// find_gaps_sphere_march is the paper's march kept as the reference the tests compare with.
// Departures: a gap must be bounded by stripe points on both sides (the paper also opens a
// gap at the start of the scan, where nothing says the opening ends), and its width is the
// distance between the bounding points, i.e. the clear width, where the paper's ‖p_c − p_e‖
// between sphere centres is 2δ narrower. And a sphere counts as occupied from min_points
// points (paper: 1): seen obliquely from 4 m, Kinect noise along the rays (σ ≈ 3 cm, 5 cm
// disparity steps) scatters a few points of the far jamb's reveal into the wall band inside
// the opening, narrowing it by up to ~8 cm, while a wall at 4.2 m seen 60° off its normal still
// puts ~10 points in a 2 cm sphere (8 mm rows, 1.6 cm columns along the wall).
// find_end_gaps (departure) handles a doorway whose far jamb is outside the view at stripe
// height but visible lower down: the stripe just ends, and the paper's march never closes it.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {

WallScan scan_wall(const std::vector<Eigen::Vector3f>& points, const WallPlane& wall,
                   const DoorwayParams& params) {
  WallScan scan;
  scan.u_min = std::numeric_limits<double>::infinity();
  scan.u_max = -std::numeric_limits<double>::infinity();
  const double band = params.wall_distance_m;
  for (const Eigen::Vector3f& p : points) {
    if (std::abs(wall.distance(p)) > band) continue;
    const double u = wall.along(p);
    ++scan.wall_points;
    if (p.z() >= params.min_height_m && p.z() <= params.door_height_m) scan.opening_u.push_back(u);
    scan.u_min = std::min(scan.u_min, u);
    scan.u_max = std::max(scan.u_max, u);
    const double dz = p.z() - params.stripe_height_m;
    if (std::abs(dz) <= params.delta_m) scan.stripe.push_back({u, dz});
  }
  return scan;
}

std::vector<StripeGap> find_gaps_sweep(std::vector<StripePoint> stripe, double delta_m,
                                       double u_begin, double u_end, int min_points) {
  struct Cover {
    double begin, end, u;
  };
  std::vector<Cover> covers;
  covers.reserve(stripe.size());
  for (const StripePoint& p : stripe) {
    const double r2 = delta_m * delta_m - p.dz * p.dz;
    if (r2 < 0 || !std::isfinite(p.u)) continue;
    const double r = std::sqrt(r2);
    covers.push_back({p.u - r, p.u + r, p.u});
  }
  std::vector<StripeGap> gaps;
  if (covers.empty()) return gaps;
  // Coverage depth along u: +1 where a point's interval begins, -1 after it ends. Intervals are
  // closed, so at equal positions the begins come first.
  std::vector<std::pair<double, int>> events;
  events.reserve(2 * covers.size());
  for (const Cover& c : covers) {
    events.emplace_back(c.begin, +1);
    events.emplace_back(c.end, -1);
  }
  std::sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  });
  // Bounding points: the nearest stripe points at or outside the gap's ends (points strictly
  // inside it, fewer than min_points at a time, bound nothing).
  std::vector<double> us;
  us.reserve(covers.size());
  for (const Cover& c : covers) us.push_back(c.u);
  std::sort(us.begin(), us.end());
  auto left_of = [&](double a) {
    const auto it = std::upper_bound(us.begin(), us.end(), a);
    return it == us.begin() ? -std::numeric_limits<double>::infinity() : *std::prev(it);
  };
  auto right_of = [&](double b) {
    const auto it = std::lower_bound(us.begin(), us.end(), b);
    return it == us.end() ? std::numeric_limits<double>::infinity() : *it;
  };

  const int needed = std::max(1, min_points);
  int depth = 0;
  bool was_covered = false, open = false;
  double gap_begin = 0;
  for (const auto& [position, step] : events) {
    const bool covered_before = depth >= needed;
    depth += step;
    const bool covered_after = depth >= needed;
    if (covered_before && !covered_after) {
      open = true;
      gap_begin = position;
    } else if (!covered_before && covered_after) {
      if (open && was_covered && position > gap_begin && gap_begin >= u_begin && position <= u_end)
        gaps.push_back({gap_begin, position, left_of(gap_begin), right_of(position)});
      open = false;
    }
    was_covered = was_covered || covered_after;
  }
  return gaps;
}

std::vector<StripeGap> find_gaps_sphere_march(const std::vector<StripePoint>& stripe,
                                              double delta_m, double step_m, double u_begin,
                                              double u_end, int min_points) {
  const int needed = std::max(1, min_points);
  std::vector<StripePoint> sorted = stripe;
  std::sort(sorted.begin(), sorted.end(),
            [](const StripePoint& a, const StripePoint& b) { return a.u < b.u; });
  // Points in the δ-sphere at p (in-plane distance, the stripe being projected on the wall):
  // their count and the smallest and largest u among them.
  struct Sphere {
    int count = 0;
    double min_u = std::numeric_limits<double>::infinity();
    double max_u = -std::numeric_limits<double>::infinity();
  };
  auto sphere_at = [&](double p) {
    Sphere s;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), p - delta_m,
                               [](const StripePoint& a, double v) { return a.u < v; });
    for (; it != sorted.end() && it->u <= p + delta_m; ++it) {
      const double du = it->u - p;
      if (du * du + it->dz * it->dz > delta_m * delta_m) continue;
      ++s.count;
      s.min_u = std::min(s.min_u, it->u);
      s.max_u = std::max(s.max_u, it->u);
    }
    return s;
  };
  std::vector<StripeGap> gaps;
  Sphere previous;
  previous.count = needed;  // Algorithm 1 line 9: N_prev <- 1
  bool open = false, bounded = false;
  StripeGap gap;
  const auto steps = static_cast<long>(std::floor((u_end - u_begin) / step_m));
  for (long k = 0; k <= steps; ++k) {
    const double p = u_begin + static_cast<double>(k) * step_m;
    const Sphere current = sphere_at(p);
    if (current.count < needed && previous.count >= needed) {  // line 15: gap starts
      open = true;
      bounded = k > 0;  // the first sphere empty: no wall point bounds the gap on the left
      gap.empty_begin = p;
      gap.left_u = previous.max_u;
    } else if (current.count >= needed && previous.count < needed && open) {  // line 17: ends
      gap.empty_end = p;
      gap.right_u = current.min_u;
      if (bounded) gaps.push_back(gap);
      open = false;
    }
    previous = current;
  }
  return gaps;
}

std::vector<StripeGap> find_end_gaps(const WallScan& scan, const DoorwayParams& params) {
  std::vector<StripeGap> gaps;
  const auto k = static_cast<std::size_t>(std::max(1, params.min_stripe_points));
  if (scan.stripe.size() < k) return gaps;
  std::vector<double> stripe_u;
  stripe_u.reserve(scan.stripe.size());
  for (const StripePoint& p : scan.stripe) stripe_u.push_back(p.u);
  std::sort(stripe_u.begin(), stripe_u.end());
  // The stripe's ends, ignoring fewer than k stray points beyond them.
  const double low = stripe_u[k - 1], high = stripe_u[stripe_u.size() - k];
  std::vector<double> above, below;  // wall points of the opening's heights beyond the ends
  for (const double u : scan.opening_u) {
    if (u > high + params.delta_m) above.push_back(u);
    if (u < low - params.delta_m) below.push_back(-u);
  }
  // The first place beyond an end where k wall points lie within 2δ: the far jamb.
  auto first_cluster = [&](std::vector<double>& us) {
    std::sort(us.begin(), us.end());
    for (std::size_t j = 0; j + k <= us.size(); ++j)
      if (us[j + k - 1] - us[j] <= 2 * params.delta_m) return us[j];
    return std::numeric_limits<double>::infinity();
  };
  const double far_above = first_cluster(above);
  if (std::isfinite(far_above))
    gaps.push_back({high + params.delta_m, far_above - params.delta_m, high, far_above});
  const double far_below = -first_cluster(below);
  if (std::isfinite(far_below))
    gaps.push_back({far_below + params.delta_m, low - params.delta_m, far_below, low});
  return gaps;
}

}  // namespace lintel::doorway
