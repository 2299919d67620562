// image.door_pairs on hand-made segments, and the whole 2D chain (equalize -> bilateral ->
// canny -> hough_lines -> door_pairs) on drawn doors at several image sizes, blank and
// noise images.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "nodes/image/image_ops.hpp"
#include "synthetic_images.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::image {
namespace {

using lintel::testing::node_registry;
using testing::share;

struct Pairs {
  DoorCandidates2D candidates;
  Boxes boxes;
};

Pairs run_pairs(Segments2D vertical, std::optional<Segments2D> horizontal, cv::Mat image,
                const std::string& params = "{}") {
  graph::NodeHarness node(node_registry(), "image.door_pairs", params);
  node.feed("vertical", std::make_shared<const Segments2D>(std::move(vertical)));
  if (horizontal)
    node.feed("horizontal", std::make_shared<const Segments2D>(std::move(*horizontal)));
  if (!image.empty()) node.feed("image", share(std::move(image)));
  node.run();
  return {*node.output<DoorCandidates2D>("candidates"), *node.output<Boxes>("boxes")};
}

Segment2D seg(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y1}};
}

const cv::Mat kFrame(480, 640, CV_8UC3, cv::Scalar::all(0));

TEST(DoorPairs, PairsTwoEdgesAndFindsTheTopEdge) {
  const Pairs p = run_pairs({seg(300, 100, 300, 400), seg(200, 102, 201, 400)},
                            Segments2D{seg(195, 101, 305, 99), seg(0, 300, 100, 300)}, kFrame);
  ASSERT_EQ(p.candidates.size(), 1u);
  const DoorCandidate2D& c = p.candidates[0];
  EXPECT_LT(c.left.a.x(), c.right.a.x());  // ordered left, right
  ASSERT_TRUE(c.top.has_value());
  EXPECT_NEAR(c.top->a.y(), 101, 1.5);
  ASSERT_EQ(p.boxes.size(), 1u);
  const Box& b = p.boxes[0];
  EXPECT_EQ(b.class_name, "door");
  EXPECT_NEAR(b.x0, 200, 1);
  EXPECT_NEAR(b.x1, 300, 1);
  EXPECT_NEAR(b.y0, 99, 2);
  EXPECT_NEAR(b.y1, 400, 1);
  EXPECT_GT(b.score, 0.9);
  EXPECT_LE(b.score, 1.0);
}

TEST(DoorPairs, WithoutAHorizontalInputOrImageStillPairsWithALowerScore) {
  const Pairs with_top = run_pairs({seg(200, 100, 200, 400), seg(300, 100, 300, 400)},
                                   Segments2D{seg(198, 100, 302, 100)}, kFrame);
  const Pairs bare =
      run_pairs({seg(200, 100, 200, 400), seg(300, 100, 300, 400)}, std::nullopt, cv::Mat());
  ASSERT_EQ(bare.boxes.size(), 1u);
  EXPECT_FALSE(bare.candidates[0].top.has_value());
  EXPECT_LT(bare.boxes[0].score, with_top.boxes[0].score);
}

TEST(DoorPairs, RejectsCloseEdgesDisjointEdgesAndWrongShapes) {
  // 15 px apart: below min_gap_frac 0.08 x 640 = 51 px.
  EXPECT_TRUE(run_pairs({seg(200, 100, 200, 400), seg(215, 100, 215, 400)}, std::nullopt, kFrame)
                  .boxes.empty());
  // No overlap in y.
  EXPECT_TRUE(run_pairs({seg(200, 20, 200, 200), seg(300, 250, 300, 460)}, std::nullopt, kFrame)
                  .boxes.empty());
  // 600 px wide, 150 px high: aspect 4 is no door.
  EXPECT_TRUE(run_pairs({seg(10, 100, 10, 250), seg(610, 100, 610, 250)}, std::nullopt, kFrame)
                  .boxes.empty());
  // Nothing at all.
  EXPECT_TRUE(run_pairs({}, Segments2D{}, kFrame).boxes.empty());
}

TEST(DoorPairs, SuppressesOverlapsAndCapsTheCount) {
  Segments2D many;
  for (int i = 0; i < 12; ++i) many.push_back(seg(40 + 50 * i, 60, 40 + 50 * i, 420));
  const Pairs capped = run_pairs(many, std::nullopt, kFrame, "{max_candidates: 2}");
  EXPECT_EQ(capped.boxes.size(), 2u);
  const Pairs all = run_pairs(many, std::nullopt, kFrame, "{max_candidates: 100, nms_iou: 0.4}");
  for (std::size_t i = 0; i < all.boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < all.boxes.size(); ++j) {
      const Box &a = all.boxes[i], &b = all.boxes[j];
      const double ix = std::max(0.0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0));
      const double iy = std::max(0.0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
      const double inter = ix * iy;
      const double uni = (a.x1 - a.x0) * (a.y1 - a.y0) + (b.x1 - b.x0) * (b.y1 - b.y0) - inter;
      EXPECT_LE(inter / uni, 0.4 + 1e-9);
    }
    if (i > 0) {
      EXPECT_LE(all.boxes[i].score, all.boxes[i - 1].score);
    }
  }
}

// fuse_iou: a kept candidate is the weighted mean of the near-identical pairs, so it does not
// jump between them when their scores swap.
TEST(DoorPairs, NearIdenticalPairsAreAveraged) {
  const Segments2D vertical{seg(200, 100, 200, 400), seg(204, 100, 204, 400),
                            seg(300, 100, 300, 400)};
  const Pairs alone = run_pairs(vertical, std::nullopt, kFrame);
  const Pairs fused = run_pairs(vertical, std::nullopt, kFrame, "{fuse_iou: 0.6}");
  ASSERT_EQ(alone.boxes.size(), 1u);
  ASSERT_EQ(fused.boxes.size(), 1u);
  EXPECT_TRUE(alone.boxes[0].x0 == 200 || alone.boxes[0].x0 == 204);
  EXPECT_GT(fused.boxes[0].x0, 200.5);
  EXPECT_LT(fused.boxes[0].x0, 203.5);
  EXPECT_GT(fused.candidates[0].left.a.x(), 200.5);
  EXPECT_LT(fused.candidates[0].left.a.x(), 203.5);
  EXPECT_NEAR(fused.boxes[0].x1, 300, 1e-9);
}

// rank_by_support: a door seen as three near-identical pairs outranks a lone pair scoring a
// little higher (max_candidates 1 keeps one of them).
TEST(DoorPairs, RankBySupportPrefersTheDoorSeenByMorePairs) {
  const Segments2D vertical{seg(40, 110, 40, 350),   seg(43, 110, 43, 350),
                            seg(46, 110, 46, 350),   seg(140, 100, 140, 350),
                            seg(460, 100, 460, 350), seg(560, 100, 560, 350)};
  const Pairs by_score = run_pairs(vertical, std::nullopt, kFrame, "{max_candidates: 1}");
  const Pairs by_support = run_pairs(vertical, std::nullopt, kFrame,
                                     "{max_candidates: 1, fuse_iou: 0.6, rank_by_support: true}");
  ASSERT_EQ(by_score.boxes.size(), 1u);
  ASSERT_EQ(by_support.boxes.size(), 1u);
  EXPECT_NEAR(by_score.boxes[0].x0, 460, 1e-9);
  EXPECT_LT(by_support.boxes[0].x0, 50);
}

TEST(DoorPairs, EmptyImageIsANodeError) {
  // An empty image fed is not the same as no image: it cannot give the size.
  graph::NodeHarness node(node_registry(), "image.door_pairs");
  node.feed("vertical", std::make_shared<const Segments2D>(Segments2D{seg(200, 100, 200, 400)}));
  node.feed("image", share(cv::Mat()));
  EXPECT_THROW(node.run(), graph::NodeError);
}

// The five nodes in a row, as pipelines/image_doors.yaml chains them, with default params.
Boxes chain(const cv::Mat& bgr) {
  graph::NodeHarness equalize(node_registry(), "image.equalize");
  graph::NodeHarness smooth(node_registry(), "image.bilateral");
  graph::NodeHarness edges(node_registry(), "image.canny");
  graph::NodeHarness lines(node_registry(), "image.hough_lines");
  graph::NodeHarness pairs(node_registry(), "image.door_pairs");
  const auto input = share(bgr);
  equalize.feed("image", input).run();
  smooth.feed("image", equalize.output<Image>("image")).run();
  edges.feed("image", smooth.output<Image>("image")).run();
  lines.feed("edges", edges.output<Image>("edges")).run();
  pairs.feed("vertical", lines.output<Segments2D>("vertical"))
      .feed("horizontal", lines.output<Segments2D>("horizontal"))
      .feed("image", input)
      .run();
  return *pairs.output<Boxes>("boxes");
}

TEST(ImageChain, FindsADrawnDoorAtSeveralSizes) {
  for (const cv::Size size :
       {cv::Size(320, 240), cv::Size(640, 480), cv::Size(1024, 768), cv::Size(600, 900)}) {
    for (double left : {0.15, 0.5}) {
      const testing::DoorScene scene = testing::door_scene(size.width, size.height, left, 7);
      const Boxes boxes = chain(scene.bgr);
      ASSERT_FALSE(boxes.empty()) << size << " left " << left;
      const Box& b = boxes[0];
      const double tol = std::max(6.0, 0.01 * size.height);  // a few px
      EXPECT_NEAR(b.x0, scene.door.x, tol) << size << " left " << left;
      EXPECT_NEAR(b.x1, scene.door.x + scene.door.width, tol) << size << " left " << left;
      EXPECT_NEAR(b.y0, scene.door.y, tol) << size << " left " << left;
      EXPECT_NEAR(b.y1, scene.door.y + scene.door.height, tol) << size << " left " << left;
      EXPECT_GT(b.score, 0.8) << size << " left " << left;
    }
  }
}

TEST(ImageChain, GreyInputGivesTheSameDoor) {
  const testing::DoorScene scene = testing::door_scene(640, 480, 0.3, 3);
  cv::Mat grey;
  cv::cvtColor(scene.bgr, grey, cv::COLOR_BGR2GRAY);
  const Boxes boxes = chain(grey);
  ASSERT_FALSE(boxes.empty());
  EXPECT_NEAR(boxes[0].x0, scene.door.x, 6);
  EXPECT_NEAR(boxes[0].x1, scene.door.x + scene.door.width, 6);
}

TEST(ImageChain, NoDoorOnBlankOrNoiseImages) {
  EXPECT_TRUE(chain(testing::blank_image(640, 480)).empty());
  for (double sigma : {5.0, 20.0, 50.0}) {
    EXPECT_TRUE(chain(testing::noise_image(640, 480, sigma, 11)).empty()) << "sigma " << sigma;
  }
}

}  // namespace
}  // namespace lintel::image
