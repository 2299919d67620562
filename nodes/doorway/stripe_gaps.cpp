// Wall stripe and gap scan (wheelchair paper, section III "Stripe Scan", Algorithm 1 lines
// 5-18). The paper marches a δ-sphere along the wall stripe with an octree radius search at
// every step; find_gaps_sweep computes the same gaps exactly from the sorted coverage
// intervals of the stripe points (a centre is empty iff no point is within δ), and
// find_gaps_sphere_march is the paper's march kept as the reference the tests compare with.
// Departures: a gap must be bounded by stripe points on both sides (the paper also opens a
// gap at the start of the scan, where nothing says the opening ends), and its width is the
// distance between the bounding points, i.e. the clear width, where the paper's ‖p_c − p_e‖
// between sphere centres is 2δ narrower.
#include <algorithm>
#include <cmath>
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
    scan.u_min = std::min(scan.u_min, u);
    scan.u_max = std::max(scan.u_max, u);
    const double dz = p.z() - params.stripe_height_m;
    if (std::abs(dz) <= params.delta_m) scan.stripe.push_back({u, dz});
  }
  return scan;
}

std::vector<StripeGap> find_gaps_sweep(std::vector<StripePoint> stripe, double delta_m,
                                       double u_begin, double u_end) {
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
  std::sort(covers.begin(), covers.end(),
            [](const Cover& a, const Cover& b) { return a.begin < b.begin; });
  // Nearest stripe point right of each position: suffix minimum of u.
  std::vector<double> suffix_min_u(covers.size() + 1, std::numeric_limits<double>::infinity());
  for (std::size_t k = covers.size(); k-- > 0;)
    suffix_min_u[k] = std::min(suffix_min_u[k + 1], covers[k].u);

  std::vector<StripeGap> gaps;
  double covered_to = -std::numeric_limits<double>::infinity();
  double left_u = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < covers.size(); ++k) {
    const Cover& c = covers[k];
    if (k > 0 && c.begin > covered_to) {
      StripeGap gap{covered_to, c.begin, left_u, suffix_min_u[k]};
      if (gap.empty_begin >= u_begin && gap.empty_end <= u_end) gaps.push_back(gap);
    }
    covered_to = std::max(covered_to, c.end);
    left_u = std::max(left_u, c.u);
  }
  return gaps;
}

std::vector<StripeGap> find_gaps_sphere_march(const std::vector<StripePoint>& stripe,
                                              double delta_m, double step_m, double u_begin,
                                              double u_end) {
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
  previous.count = 1;  // Algorithm 1 line 9: N_prev <- 1
  bool open = false, bounded = false;
  StripeGap gap;
  const auto steps = static_cast<long>(std::floor((u_end - u_begin) / step_m));
  for (long k = 0; k <= steps; ++k) {
    const double p = u_begin + static_cast<double>(k) * step_m;
    const Sphere current = sphere_at(p);
    if (current.count == 0 && previous.count > 0) {  // line 15: gap starts
      open = true;
      bounded = k > 0;  // the first sphere empty: no wall point bounds the gap on the left
      gap.empty_begin = p;
      gap.left_u = previous.max_u;
    } else if (current.count > 0 && previous.count == 0 && open) {  // line 17: gap ends
      gap.empty_end = p;
      gap.right_u = current.min_u;
      if (bounded) gaps.push_back(gap);
      open = false;
    }
    previous = current;
  }
  return gaps;
}

}  // namespace lintel::doorway
