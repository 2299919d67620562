// The depth camera models against their specification: exact ray-cast depth with noise off,
// Kinect axial noise sigma(z) = 1.2 mm + 1.9 mm (z - 0.4)^2 (Nguyen et al. 2012) within 20% at
// 1, 2 and 4 m, 1/8 px disparity quantisation, grazing-angle and specular dropouts, glass,
// range limits, the ToF variant, and seed determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sim_test_utils.hpp"

namespace lintel::sim {
namespace {

using testing::build;
using testing::centre_patch;
using testing::frontal_wall_yaml;

const std::string kKinect =
    "  depth: {model: kinect, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n";

DepthImage render(const testing::Built& b, std::uint64_t seed = 1, int frame = 0) {
  const World world(*b.scene, 0);
  return render_depth(world, *b.scenario.depth, b.scenario.depth->mount.T_base_sensor(), seed,
                      frame);
}

TEST(SimDepth, ExactPlaneWithoutNoise) {
  const auto b = build(frontal_wall_yaml(
      2.0, "  depth: {noise: false, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n"));
  const DepthImage depth = render(b);
  int hits = 0;
  for (const float z : depth.z) {
    if (z == 0) continue;
    ++hits;
    ASSERT_NEAR(z, 2.0, 1e-6);
  }
  EXPECT_GT(hits, 640 * 480 / 2);
}

TEST(SimDepth, KinectAxialNoiseFollowsNguyen2012) {
  for (const double z : {1.0, 2.0, 4.0}) {
    const auto b = build(frontal_wall_yaml(z, kKinect));
    const std::vector<double> values = centre_patch(render(b), 60);
    ASSERT_GT(values.size(), 10000u);
    const double expected = 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4);
    const double measured = testing::stddev(values);
    EXPECT_NEAR(measured, expected, 0.2 * expected) << "at " << z << " m";
    EXPECT_NEAR(testing::mean(values), z, 0.3 * expected) << "bias at " << z << " m";
  }
}

TEST(SimDepth, DisparityIsQuantisedToAnEighthPixel) {
  const auto b = build(frontal_wall_yaml(4.0, kKinect));
  const std::vector<double> values = centre_patch(render(b), 60);
  const double bf = 0.075 * 525;
  std::set<long> levels;
  for (const double z : values) {
    const double eighths = bf / z * 8;  // disparity in 1/8 px
    ASSERT_NEAR(eighths, std::round(eighths), 1e-3) << z;
    levels.insert(std::lround(eighths));
  }
  EXPECT_LT(levels.size(), 12u);  // a handful of levels ~5 cm apart at 4 m
  EXPECT_GT(levels.size(), 2u);
}

TEST(SimDepth, GrazingIncidenceOnTheFloorDropsOut) {
  // Camera 1 m above an endless floor, looking horizontally: a pixel whose ray is e degrees
  // below the horizon meets the floor at 90 - e degrees incidence.
  const auto b = build(
      "name: floor\nscene: {}\nsensors:\n"
      "  depth: {noise: false, max_range: 100, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n");
  const DepthImage depth = render(b);
  for (int v = 240; v < 480; ++v) {
    const double below_deg = std::atan((v - 239.5) / 525.0) * 180 / 3.14159265358979;
    const float z = depth.z[static_cast<std::size_t>(v * 640 + 320)];
    if (below_deg < 9.5) {
      EXPECT_EQ(z, 0.0f) << "row " << v;
    }
    if (below_deg > 10.5) {
      EXPECT_GT(z, 0.0f) << "row " << v;
    }
  }
}

TEST(SimDepth, SpecularSurfacesDropOutAndRangeIsLimited) {
  // A metal wall: ~70% of the pixels have no return.
  std::string yaml = frontal_wall_yaml(2.0, kKinect);
  yaml.replace(yaml.find("thickness: 0.1"), 14, "thickness: 0.1\n      material: metal");
  const std::vector<double> shiny = centre_patch(render(build(yaml)), 50);
  EXPECT_NEAR(static_cast<double>(shiny.size()) / (100 * 100), 0.3, 0.05);
  // Beyond 8 m there is nothing.
  const DepthImage far = render(build(frontal_wall_yaml(8.5, kKinect)));
  for (const float z : far.z) ASSERT_EQ(z, 0.0f);
}

TEST(SimDepth, GlassIsInvisibleButTheWallBehindIsSeen) {
  const std::string glass =
      "    - {id: pane, start: [1.5, -30], end: [1.5, 30], height: 20, thickness: 0.01, material: "
      "glass}\n";
  const auto b = build(frontal_wall_yaml(
      3.0, "  depth: {noise: false, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n", glass));
  const std::vector<double> values = centre_patch(render(b), 50);
  ASSERT_EQ(values.size(), 100u * 100u);
  for (const double z : values) ASSERT_NEAR(z, 3.0, 1e-6);
}

TEST(SimDepth, TimeOfFlightNoiseIsFlat) {
  const auto b = build(frontal_wall_yaml(
      3.0, "  depth: {model: tof, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n"));
  const std::vector<double> values = centre_patch(render(b), 60);
  EXPECT_NEAR(testing::stddev(values), 0.0025, 0.0005);
  EXPECT_EQ(b.scenario.depth->min_range, 0.25);
  EXPECT_EQ(b.scenario.depth->max_range, 9.0);
}

// Phone LiDAR: sigma(z) = 4 mm + 6 mm z, half of the variance on a 24x24 dot grid and bilinear
// between the dots. Over a 120 x 120 px patch the smooth half keeps about 4/9 of its variance
// (bilinear interpolation of independent dots), so the spread is sqrt(0.5 + 0.5 * 4/9) = 0.85
// sigma(z): checked within 15% of that at 1 and 3 m (one frame: ~130 dots in the patch, so the
// smooth half's own sample spread is ~10%). Neighbouring pixels share the smooth part: their errors
// correlate (independent noise alone would give a correlation of 0 +- 0.01 over these 14,000
// pairs).
TEST(SimDepth, PhoneLidarNoiseGrowsWithRangeAndIsSpatiallyCorrelated) {
  const std::string lidar =
      "  depth: {model: lidar, mount: {xyz: [0, 0, 1], rpy_deg: [-90, 0, -90]}}\n";
  for (const double z : {1.0, 3.0}) {
    const auto b = build(frontal_wall_yaml(z, lidar));
    ASSERT_EQ(b.scenario.depth->camera.width, 256);
    ASSERT_EQ(b.scenario.depth->camera.height, 192);
    const DepthImage depth = render(b);
    const std::vector<double> values = centre_patch(depth, 60);
    ASSERT_GT(values.size(), 10000u);
    const double sigma = 0.004 + 0.006 * z;
    EXPECT_NEAR(testing::stddev(values), 0.85 * sigma, 0.15 * 0.85 * sigma) << "at " << z << " m";
    EXPECT_NEAR(testing::mean(values), z, sigma) << "bias at " << z << " m";
    const double m = testing::mean(values);
    double cross = 0, square = 0;
    for (int v = depth.height / 2 - 60; v < depth.height / 2 + 60; ++v)
      for (int u = depth.width / 2 - 60; u < depth.width / 2 + 59; ++u) {
        const double a = depth.z[static_cast<std::size_t>(v * depth.width + u)] - m;
        const double c = depth.z[static_cast<std::size_t>(v * depth.width + u + 1)] - m;
        cross += a * c;
        square += a * a;
      }
    EXPECT_GT(cross / square, 0.1) << "at " << z << " m";
  }
}

TEST(SimDepth, SameSeedSameNoiseOtherSeedOtherNoise) {
  const auto b = build(frontal_wall_yaml(2.0, kKinect));
  EXPECT_EQ(render(b, 7).z, render(b, 7).z);
  EXPECT_NE(render(b, 7).z, render(b, 8).z);
  EXPECT_NE(render(b, 7, 0).z, render(b, 7, 1).z);  // frames differ too
}

}  // namespace
}  // namespace lintel::sim
