// The tilting laser against the Hokuyo UTM-30LX specification: 0.25 deg steps over 270 deg
// (1081 beams) measured from the output cloud, range noise sigma 1 cm, glass invisible,
// intensity from reflectivity and incidence, and one scan line per tilt step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim_test_utils.hpp"

namespace lintel::sim {
namespace {

using testing::build;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// A 10 m x 10 m closed room around the laser (at 1 m height), so every beam returns.
std::string room(const std::string& laser) {
  return "name: room\nscene:\n  walls:\n"
         "    - {id: east, start: [5, -5], end: [5, 5], height: 6}\n"
         "    - {id: north, start: [5, 5], end: [-5, 5], height: 6}\n"
         "    - {id: west, start: [-5, 5], end: [-5, -5], height: 6}\n"
         "    - {id: south, start: [-5, -5], end: [5, -5], height: 6}\n"
         "sensors:\n  laser: {" +
         laser + "}\n";
}

std::vector<LaserPoint> render(const testing::Built& b, std::uint64_t seed = 1) {
  const World world(*b.scene, 0);
  return render_laser(world, *b.scenario.laser, b.scenario.laser->mount.T_base_sensor(), seed, 0);
}

TEST(SimLaser, AngularStepAndFieldOfViewFromTheCloud) {
  const auto b = build(room("tilt_min_deg: 0, tilt_max_deg: 0, noise: false"));
  const std::vector<LaserPoint> points = render(b);
  ASSERT_EQ(points.size(), 1081u);
  std::vector<double> azimuth;
  for (const LaserPoint& p : points) {
    EXPECT_NEAR(p.z, 0.0, 1e-5);
    azimuth.push_back(std::atan2(p.y, p.x) * kRadToDeg);
  }
  std::sort(azimuth.begin(), azimuth.end());
  EXPECT_NEAR(azimuth.back() - azimuth.front(), 270.0, 1e-3);
  for (std::size_t i = 1; i < azimuth.size(); ++i)
    ASSERT_NEAR(azimuth[i] - azimuth[i - 1], 0.25, 1e-3);
}

TEST(SimLaser, TiltSweepGivesOneLinePerStep) {
  const auto b = build(room("tilt_min_deg: -30, tilt_max_deg: 30, tilt_step_deg: 2, noise: false"));
  const std::vector<LaserPoint> points = render(b);
  EXPECT_EQ(points.size(), 1081u * 31u);
  // The forward beam of the first line points 30 deg up (tilt positive = down).
  EXPECT_GT(points[540].z, 0);
  EXPECT_NEAR(std::atan2(points[540].z, points[540].x) * kRadToDeg, 30.0, 1e-3);
}

TEST(SimLaser, RangeNoiseIsOneCentimetre) {
  const auto b = build(room("tilt_min_deg: -20, tilt_max_deg: 20, tilt_step_deg: 0.5"));
  std::vector<double> errors;
  for (const LaserPoint& p : render(b)) {
    if (std::fabs(p.y) > 3 || std::fabs(p.x - 4.94) > 0.1)
      continue;  // east wall, front face x = 4.94
    const double range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    errors.push_back(range - range * 4.94 / p.x);  // measured minus true range along the beam
  }
  ASSERT_GT(errors.size(), 10000u);
  EXPECT_NEAR(testing::stddev(errors), 0.01, 0.002);
  EXPECT_NEAR(testing::mean(errors), 0.0, 0.001);
}

TEST(SimLaser, GlassGivesNoReturnsTheWallBehindDoes) {
  std::string yaml = room("tilt_min_deg: 0, tilt_max_deg: 0, noise: false");
  yaml.replace(yaml.find("sensors:"), 0,
               "    - {id: pane, start: [2, -5], end: [2, 5], height: 6, thickness: 0.01, "
               "material: glass}\n");
  // "walls:" list continues: the pane is appended to the scene's walls.
  const auto b = build(yaml);
  for (const LaserPoint& p : render(b))
    if (std::fabs(std::atan2(p.y, p.x)) < 0.5) {
      ASSERT_NEAR(p.x, 4.94, 1e-4);
    }
}

TEST(SimLaser, IntensityFollowsReflectivityAndIncidence) {
  const auto b = build(room("tilt_min_deg: 0, tilt_max_deg: 0, noise: false"));
  const std::vector<LaserPoint> points = render(b);
  const LaserPoint& ahead = points[540];  // straight at the east wall (wall: reflectivity 0.8)
  EXPECT_NEAR(ahead.intensity, 4000 * 0.8, 1e-2);
  for (const LaserPoint& p : points) {
    if (p.x < 4.9 || std::fabs(p.y) > 4.9) continue;  // east wall: cos(incidence) = x / range
    const double range = std::sqrt(p.x * p.x + p.y * p.y);
    ASSERT_NEAR(p.intensity, 3200 * p.x / range, 0.05);
  }
}

}  // namespace
}  // namespace lintel::sim
