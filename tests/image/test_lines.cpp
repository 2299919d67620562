// image.hough_lines through graph::NodeHarness and merge_collinear: the vertical and
// horizontal tolerances, minimum lengths as fractions of the height, end-point order, merging
// of fragments, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "graph/testing.hpp"
#include "nodes/image/image_ops.hpp"
#include "synthetic_images.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::image {
namespace {

using lintel::testing::node_registry;
using testing::share;

struct Lines {
  Segments2D segments, vertical, horizontal;
};

Lines run_hough(cv::Mat edges, const std::string& params = "{}") {
  graph::NodeHarness node(node_registry(), "image.hough_lines", params);
  node.feed("edges", share(std::move(edges)));
  node.run();
  return {*node.output<Segments2D>("segments"), *node.output<Segments2D>("vertical"),
          *node.output<Segments2D>("horizontal")};
}

// A line of `length` px through `centre` at `deg` from the image vertical, drawn 1 px wide.
void draw_tilted(cv::Mat& edges, cv::Point2d centre, double length, double deg) {
  const double t = deg * M_PI / 180.0;
  const cv::Point2d half(0.5 * length * std::sin(t), 0.5 * length * std::cos(t));
  cv::line(edges, centre - half, centre + half, cv::Scalar(255), 1, cv::LINE_8);
}

TEST(HoughLines, KeepsLinesWithinTheVerticalToleranceOnly) {
  cv::Mat edges(480, 640, CV_8UC1, cv::Scalar(0));
  draw_tilted(edges, {150, 240}, 300, 5);   // kept at a 10 deg tolerance
  draw_tilted(edges, {450, 240}, 300, 20);  // neither vertical nor horizontal
  const Lines at10 = run_hough(edges, "{vertical_tolerance_deg: 10}");
  ASSERT_EQ(at10.vertical.size(), 1u);
  EXPECT_NEAR(at10.vertical[0].a.x() + at10.vertical[0].b.x(), 300, 6);
  EXPECT_TRUE(at10.horizontal.empty());
  EXPECT_GE(at10.segments.size(), 2u);
  const Lines at25 = run_hough(edges, "{vertical_tolerance_deg: 25}");
  EXPECT_EQ(at25.vertical.size(), 2u);
  const Lines at3 = run_hough(edges, "{vertical_tolerance_deg: 3}");
  EXPECT_TRUE(at3.vertical.empty());
}

TEST(HoughLines, VerticalSegmentsStartAtTheUpperEndAndHorizontalAtTheLeft) {
  cv::Mat edges(240, 320, CV_8UC1, cv::Scalar(0));
  cv::line(edges, {100, 200}, {104, 40}, cv::Scalar(255));  // drawn bottom to top
  cv::line(edges, {280, 30}, {150, 36}, cv::Scalar(255));   // drawn right to left
  const Lines lines = run_hough(edges);
  ASSERT_EQ(lines.vertical.size(), 1u);
  EXPECT_LT(lines.vertical[0].a.y(), lines.vertical[0].b.y());
  EXPECT_NEAR(lines.vertical[0].a.y(), 40, 3);
  EXPECT_NEAR(lines.vertical[0].b.y(), 200, 3);
  ASSERT_EQ(lines.horizontal.size(), 1u);
  EXPECT_LT(lines.horizontal[0].a.x(), lines.horizontal[0].b.x());
  EXPECT_NEAR(lines.horizontal[0].a.x(), 150, 3);
  EXPECT_NEAR(lines.horizontal[0].b.x(), 280, 3);
}

TEST(HoughLines, MinimumVerticalLengthIsAFractionOfTheImageHeight) {
  for (int height : {240, 960}) {
    cv::Mat edges(height, height * 4 / 3, CV_8UC1, cv::Scalar(0));
    const double h = height;
    cv::line(edges, cv::Point2d(0.2 * h, 0.1 * h), cv::Point2d(0.2 * h, 0.25 * h),
             cv::Scalar(255));  // 0.15 h
    cv::line(edges, cv::Point2d(0.6 * h, 0.1 * h), cv::Point2d(0.6 * h, 0.4 * h),
             cv::Scalar(255));  // 0.30 h
    const Lines lines =
        run_hough(edges, "{min_vertical_length_frac: 0.2, min_vertical_length_px: 0}");
    ASSERT_EQ(lines.vertical.size(), 1u) << "height " << height;
    EXPECT_NEAR(lines.vertical[0].a.x(), 0.6 * h, 2) << "height " << height;
  }
}

TEST(HoughLines, MergesFragmentsOfOneEdge) {
  cv::Mat edges(480, 640, CV_8UC1, cv::Scalar(0));
  cv::line(edges, {300, 50}, {301, 180}, cv::Scalar(255));   // a handle breaks the edge
  cv::line(edges, {301, 195}, {303, 420}, cv::Scalar(255));  // 15 px gap
  const Lines merged = run_hough(edges, "{max_gap_px: 3}");
  ASSERT_EQ(merged.vertical.size(), 1u);
  EXPECT_NEAR(merged.vertical[0].a.y(), 50, 3);
  EXPECT_NEAR(merged.vertical[0].b.y(), 420, 3);
  const Lines apart =
      run_hough(edges, "{max_gap_px: 3, merge: false, extend: false, min_vertical_length_frac: 0}");
  EXPECT_GE(apart.vertical.size(), 2u);
}

TEST(MergeCollinear, KeepsParallelEdgesApartAndJoinsDuplicates) {
  const Segments2D in{
      {{100, 10}, {100, 100}},   // one edge ...
      {{101, 60}, {101, 200}},   // ... overlapping duplicate, 1 px over
      {{110, 10}, {110, 200}},   // a parallel edge 10 px away stays separate
      {{100, 300}, {100, 400}},  // same line but 100 px further down: too far
  };
  const Segments2D out = merge_collinear(in, true, 3, 20);
  ASSERT_EQ(out.size(), 3u);
  bool joined = false;
  for (const Segment2D& s : out) {
    if (std::abs(s.a.y() - 10) < 1e-6 && std::abs(s.b.y() - 200) < 1e-6 && s.a.x() < 105)
      joined = true;
  }
  EXPECT_TRUE(joined);
}

TEST(HoughLines, BlankEdgesGiveNoSegments) {
  const Lines lines = run_hough(cv::Mat(120, 160, CV_8UC1, cv::Scalar(0)));
  EXPECT_TRUE(lines.segments.empty());
  EXPECT_TRUE(lines.vertical.empty());
  EXPECT_TRUE(lines.horizontal.empty());
}

TEST(HoughLines, EmptyOrColourEdgeMapIsANodeError) {
  EXPECT_THROW(run_hough(cv::Mat()), graph::NodeError);
  EXPECT_THROW(run_hough(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0))), graph::NodeError);
}

// method lsd: the LSD line segment detector on the image the edges come from. A dark door on
// a lighter wall gives its two side edges (and the top edge), and the same segments when the
// image gets invisible noise (sigma 1 grey level): LSD's segments depend on the pixels around
// them only.
Lines run_lsd(const cv::Mat& grey) {
  graph::NodeHarness node(node_registry(), "image.hough_lines", "{method: lsd}");
  node.feed("edges", share(canny(grey, {})));
  node.feed("image", share(grey));
  node.run();
  return {*node.output<Segments2D>("segments"), *node.output<Segments2D>("vertical"),
          *node.output<Segments2D>("horizontal")};
}
cv::Mat drawn_door() {
  cv::Mat grey(480, 640, CV_8UC1, cv::Scalar(170));
  cv::rectangle(grey, cv::Rect(250, 90, 140, 360), cv::Scalar(90), cv::FILLED);
  cv::GaussianBlur(grey, grey, cv::Size(5, 5), 1.0);
  return grey;
}
TEST(HoughLines, LsdFindsTheDoorEdgesOnTheImage) {
  const Lines lines = run_lsd(drawn_door());
  ASSERT_GE(lines.vertical.size(), 2u);
  bool left = false, right = false;
  for (const Segment2D& s : lines.vertical) {
    EXPECT_LT(s.a.y(), s.b.y());  // a = upper end
    left = left || (std::abs(s.a.x() - 249.5) < 2 && s.length() > 300);
    right = right || (std::abs(s.a.x() - 389.5) < 2 && s.length() > 300);
  }
  EXPECT_TRUE(left && right);
  EXPECT_FALSE(lines.horizontal.empty());
}
TEST(HoughLines, LsdGivesTheSameSegmentsUnderInvisibleNoise) {
  const cv::Mat clean = drawn_door();
  cv::Mat noise(clean.size(), CV_32F), noisy;
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  clean.convertTo(noisy, CV_32F);
  noisy += noise;
  noisy.convertTo(noisy, CV_8U);
  const Lines a = run_lsd(clean), b = run_lsd(noisy);
  ASSERT_EQ(a.vertical.size(), b.vertical.size());
  for (std::size_t i = 0; i < a.vertical.size(); ++i) {
    double best = 1e9;
    for (const Segment2D& t : b.vertical)
      best = std::min(best, (a.vertical[i].a - t.a).norm() + (a.vertical[i].b - t.b).norm());
    EXPECT_LT(best, 3.0) << "segment " << i;
  }
}
TEST(HoughLines, LsdWithoutTheImageIsANodeError) {
  graph::NodeHarness node(node_registry(), "image.hough_lines", "{method: lsd}");
  node.feed("edges", share(cv::Mat(48, 64, CV_8UC1, cv::Scalar(0))));
  EXPECT_THROW(node.run(), graph::NodeError);
}

}  // namespace
}  // namespace lintel::image
