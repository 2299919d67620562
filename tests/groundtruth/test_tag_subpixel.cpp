// Sub-pixel refinement of tag corners (groundtruth/tag_subpixel.hpp) on a drawn tag border whose
// corners are known exactly: each pixel holds the area fraction of the square it covers (32 x 32
// samples in pixels on an edge, linear light), encoded with the sRGB curve as a camera would.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "groundtruth/tag_subpixel.hpp"

namespace lintel::groundtruth {
namespace {

struct DrawnSquare {
  int width = 320, height = 240;
  std::vector<std::uint8_t> pixels;
  std::array<Eigen::Vector2d, 4> corners;  // detector order: counter-clockwise in the tag frame
  GrayView view() const { return {pixels.data(), width, height, width}; }
};

DrawnSquare drawn_square(double side, double angle_deg, Eigen::Vector2d centre, double dark,
                         double light) {
  DrawnSquare s;
  const double a = angle_deg * M_PI / 180.0;
  const Eigen::Vector2d u(std::cos(a), std::sin(a)), v(-std::sin(a), std::cos(a));
  const double h = side / 2;
  // Bottom-left, bottom-right, top-right, top-left of the upright tag (image y down).
  s.corners = {centre - h * u + h * v, centre + h * u + h * v, centre + h * u - h * v,
               centre - h * u - h * v};
  s.pixels.resize(static_cast<std::size_t>(s.width * s.height));
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      // 32 x 32 samples in pixels an edge may cross (coverage to 1/64 px), one sample elsewhere.
      const Eigen::Vector2d q0 = Eigen::Vector2d(x, y) - centre;
      const bool near_edge =
          std::abs(std::abs(q0.dot(u)) - h) < 1.0 || std::abs(std::abs(q0.dot(v)) - h) < 1.0;
      const int n = near_edge ? 32 : 1;
      int inside = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const Eigen::Vector2d q =
              Eigen::Vector2d(x - 0.5 + (i + 0.5) / n, y - 0.5 + (j + 0.5) / n) - centre;
          inside += std::abs(q.dot(u)) <= h && std::abs(q.dot(v)) <= h;
        }
      const double linear = light + (dark - light) * inside / static_cast<double>(n * n);
      const double encoded =
          linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
      s.pixels[static_cast<std::size_t>(y * s.width + x)] =
          static_cast<std::uint8_t>(std::lround(std::clamp(encoded, 0.0, 1.0) * 255));
    }
  return s;
}

TEST(TagSubpixel, RefinedCornersOfADrawnBorderWithinFiveHundredthsOfAPixel) {
  for (const double angle : {0.0, 17.0, 38.0}) {
    const DrawnSquare square = drawn_square(80, angle, {160.37, 120.81}, 0.03, 0.85);
    std::array<Eigen::Vector2d, 4> corners = square.corners;
    // libapriltag-like starting error: each corner off by up to 0.4 px.
    corners[0] += Eigen::Vector2d(0.3, -0.25);
    corners[1] += Eigen::Vector2d(-0.4, 0.1);
    corners[2] += Eigen::Vector2d(0.2, 0.35);
    corners[3] += Eigen::Vector2d(-0.1, -0.3);
    ASSERT_TRUE(refine_tag_corners(square.view(), corners, 8)) << angle;
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_LT((corners[k] - square.corners[k]).norm(), 0.05)
          << "angle " << angle << " corner " << k;
  }
}

TEST(TagSubpixel, LowContrastOrTinyTagsKeepTheirCorners) {
  const DrawnSquare faint = drawn_square(80, 10, {160.2, 120.4}, 0.50, 0.52);
  std::array<Eigen::Vector2d, 4> corners = faint.corners;
  corners[0].x() += 0.3;
  const auto before = corners;
  EXPECT_FALSE(refine_tag_corners(faint.view(), corners, 8));
  EXPECT_EQ(corners, before);
  const DrawnSquare tiny = drawn_square(12, 10, {160.2, 120.4}, 0.03, 0.85);  // 1.5 px cells
  corners = tiny.corners;
  EXPECT_FALSE(refine_tag_corners(tiny.view(), corners, 8));
}

}  // namespace
}  // namespace lintel::groundtruth
