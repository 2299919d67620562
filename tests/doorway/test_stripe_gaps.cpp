// The stripe gap scan: the sorted 1-D sweep against the paper's δ-sphere march (Algorithm 1
// lines 9-33), and gaps with known answers.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "nodes/doorway/doorway_detector.hpp"

namespace lintel::doorway {
namespace {

std::vector<StripePoint> line(double from, double to, double step, double dz = 0) {
  std::vector<StripePoint> out;
  for (double u = from; u <= to + 1e-9; u += step) out.push_back({u, dz});
  return out;
}

TEST(StripeGaps, OneGapBoundedByItsPoints) {
  auto stripe = line(0.0, 1.0, 0.01);
  const auto right = line(1.9, 3.0, 0.01);
  stripe.insert(stripe.end(), right.begin(), right.end());
  const auto gaps = find_gaps_sweep(stripe, 0.02, 0.0, 3.0);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].left_u, 1.0, 1e-9);
  EXPECT_NEAR(gaps[0].right_u, 1.9, 1e-9);
  EXPECT_NEAR(gaps[0].width(), 0.9, 1e-9);
  EXPECT_NEAR(gaps[0].empty_begin, 1.02, 1e-9);  // sphere centres are empty beyond δ
  EXPECT_NEAR(gaps[0].empty_end, 1.88, 1e-9);
}

TEST(StripeGaps, PointsCloserThanTwoDeltaLeaveNoGap) {
  EXPECT_TRUE(find_gaps_sweep(line(0.0, 2.0, 0.039), 0.02, 0.0, 2.0).empty());
  EXPECT_EQ(find_gaps_sweep(line(0.0, 2.0, 0.041), 0.02, 0.0, 2.0).size(), 48u);
}

TEST(StripeGaps, PointsOffTheStripeCentreCoverLess) {
  // At dz = δ a point covers only its own u: a gap opens between points 1 cm apart.
  EXPECT_EQ(find_gaps_sweep(line(0.0, 0.1, 0.01, 0.02), 0.02, 0.0, 0.1).size(), 10u);
  EXPECT_FALSE(find_gaps_sweep(line(0.0, 0.1, 0.01, 0.0199), 0.02, 0.0, 0.1).empty());
  EXPECT_TRUE(find_gaps_sweep(line(0.0, 0.1, 0.01, 0.015), 0.02, 0.0, 0.1).empty());
}

TEST(StripeGaps, NoGapAtTheEndsOfTheWallOrInAnEmptyStripe) {
  EXPECT_TRUE(find_gaps_sweep(line(1.0, 2.0, 0.01), 0.02, 0.0, 3.0).empty());
  EXPECT_TRUE(find_gaps_sphere_march(line(1.0, 2.0, 0.01), 0.02, 0.01, 0.0, 3.0).empty());
  EXPECT_TRUE(find_gaps_sweep({}, 0.02, 0.0, 3.0).empty());
  EXPECT_TRUE(find_gaps_sphere_march({}, 0.02, 0.01, 0.0, 3.0).empty());
}

// The requirement: the sweep and the march find the same gaps. The march samples
// centres every `step`, so each of its gap ends lies within one step after the sweep's exact
// end, and it misses only gaps shorter than a step.
TEST(StripeGaps, SweepEqualsSphereMarchOnRandomStripes) {
  std::mt19937 rng(42);
  const double delta = 0.02, step = 0.005;
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<StripePoint> stripe;
    // |dz| <= 0.8 δ: every point covers at least ±0.6 δ, more than a march step, so the march
    // sees every covered stretch (narrower ones it steps over, merging two gaps).
    std::uniform_real_distribution<double> dz(-0.8 * delta, 0.8 * delta), jitter(0.0, 0.03);
    const bool centred = trial % 2 == 0;  // on the stripe centre line every point covers ±δ
    double u = 0;
    while (u < 6.0) {
      stripe.push_back({u, centred ? 0.0 : dz(rng)});
      u += jitter(rng);
      if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.01)
        u += std::uniform_real_distribution<double>(0.1, 1.5)(rng);  // an opening
    }
    const double u_end = stripe.back().u;
    const int min_points = trial % 4 < 2 ? 1 : 3;  // the paper's rule, and ours
    const auto sweep = find_gaps_sweep(stripe, delta, 0.0, u_end, min_points);
    // Exactness: a sphere centre is occupied (>= min_points points within δ, brute force)
    // iff it lies in no sweep gap, between the first and last occupied centre.
    auto occupied = [&](double p) {
      int n = 0;
      for (const auto& q : stripe) n += (q.u - p) * (q.u - p) + q.dz * q.dz <= delta * delta;
      return n >= min_points;
    };
    double first = -1, last = -1;
    for (double p = 0; p <= u_end; p += 0.001)
      if (occupied(p)) (first < 0 ? first : last) = p, last = p;
    for (double p = first; p <= last; p += 0.001) {
      const bool in_gap = std::any_of(sweep.begin(), sweep.end(), [&](const StripeGap& g) {
        return p > g.empty_begin && p < g.empty_end;
      });
      ASSERT_NE(in_gap, occupied(p)) << "trial " << trial << " at u = " << p;
    }
    if (min_points > 1) continue;  // the march below steps over occupied stretches < a step
    const auto march = find_gaps_sphere_march(stripe, delta, step, 0.0, u_end, min_points);
    std::vector<StripeGap> long_sweep;
    for (const auto& g : sweep)
      if (g.empty_end - g.empty_begin > step) long_sweep.push_back(g);
    // The march may also catch some shorter ones; match each long sweep gap to a march gap.
    std::size_t m = 0;
    for (const auto& g : long_sweep) {
      while (m < march.size() && march[m].empty_end < g.empty_begin) ++m;
      ASSERT_LT(m, march.size()) << "trial " << trial;
      EXPECT_GT(march[m].empty_begin, g.empty_begin - 1e-9) << "trial " << trial;
      EXPECT_LE(march[m].empty_begin, g.empty_begin + step + 1e-9) << "trial " << trial;
      EXPECT_GE(march[m].empty_end, g.empty_end - 1e-9) << "trial " << trial;
      EXPECT_LE(march[m].empty_end, g.empty_end + step + 1e-9) << "trial " << trial;
      if (centred && min_points == 1) {  // bounding points are then exactly the same points
        EXPECT_DOUBLE_EQ(march[m].left_u, g.left_u) << "trial " << trial;
        EXPECT_DOUBLE_EQ(march[m].right_u, g.right_u) << "trial " << trial;
      }
    }
    EXPECT_LE(march.size(), sweep.size()) << "trial " << trial;
  }
}

TEST(StripeGaps, AFewPointsInsideAGapDoNotCloseItWhenSpheresNeedMore) {
  auto stripe = line(0.0, 1.0, 0.005);  // 9 points per δ-sphere on the wall
  const auto right = line(1.9, 3.0, 0.005);
  stripe.insert(stripe.end(), right.begin(), right.end());
  stripe.push_back({1.8, 0.0});  // two stray points in the opening, 4 cm apart
  stripe.push_back({1.84, 0.0});
  EXPECT_EQ(find_gaps_sweep(stripe, 0.02, 0.0, 3.0, 1).size(), 2u);  // the paper: split
  const auto gaps = find_gaps_sweep(stripe, 0.02, 0.0, 3.0, 3);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].left_u, 1.0, 1e-9);  // the stray points bound nothing
  EXPECT_NEAR(gaps[0].right_u, 1.9, 1e-9);
  const auto march = find_gaps_sphere_march(stripe, 0.02, 0.005, 0.0, 3.0, 3);
  ASSERT_EQ(march.size(), 1u);
  EXPECT_NEAR(march[0].empty_begin, gaps[0].empty_begin, 0.005 + 1e-9);
  EXPECT_NEAR(march[0].empty_end, gaps[0].empty_end, 0.005 + 1e-9);
}

// A doorway whose far jamb is out of view at stripe height but seen lower down: the stripe
// simply ends; find_end_gaps closes the gap at the jamb. A wall continuing lower down closes
// it at once instead (no wide gap).
TEST(EndGaps, TheWallSeenAtOtherHeightsClosesAGapAtTheStripeEnd) {
  WallPlane wall;  // x = 3 facing the origin: d = 3 - x, u = -y
  wall.normal = {-1, 0};
  wall.offset = 3;
  DoorwayParams params;
  std::vector<Eigen::Vector3f> points;
  auto add = [&](double u, double z) {
    points.emplace_back(3.0f, static_cast<float>(-u), static_cast<float>(z));
  };
  for (double u = 0; u <= 1.0 + 1e-9; u += 0.005)
    for (double z = 0.2; z <= 2.4; z += 0.01) add(u, z);
  for (double u = 1.9; u <= 2.0; u += 0.005) add(u, 0.3);  // the jamb, low in the view only
  auto gaps = find_end_gaps(scan_wall(points, wall, params), params);
  ASSERT_EQ(gaps.size(), 1u);
  // The stripe's end is its min_stripe_points-th point from the end: within one 5 mm column.
  EXPECT_NEAR(gaps[0].left_u, 1.0, 0.0051);
  EXPECT_NEAR(gaps[0].right_u, 1.9, 1e-6);
  for (double u = 1.0; u <= 1.9; u += 0.005) add(u, 0.5);  // wall continues lower down
  gaps = find_end_gaps(scan_wall(points, wall, params), params);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_LT(gaps[0].width(), 0.05);
}

}  // namespace
}  // namespace lintel::doorway
