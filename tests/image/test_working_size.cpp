// image.resize and image.map_to_input through graph::NodeHarness, and the functions behind
// them: the working size, the camera scaled consistently with the pixels, the mapping back
// into the input image's pixels, bad input.
#include <gtest/gtest.h>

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

TEST(WorkingSize, LongerSideBecomesTheWorkingSizeWithTheAspectKept) {
  const ResizeParams p{.long_side_px = 640, .upscale = true};
  EXPECT_EQ(working_size({1920, 1440}, p), cv::Size(640, 480));
  EXPECT_EQ(working_size({1440, 1920}, p), cv::Size(480, 640));
  EXPECT_EQ(working_size({1024, 683}, p), cv::Size(640, 427));  // 426.9 rounded
  EXPECT_EQ(working_size({256, 192}, p), cv::Size(640, 480));
  EXPECT_EQ(working_size({640, 480}, p), cv::Size(640, 480));
  EXPECT_EQ(working_size({256, 192}, {.long_side_px = 640, .upscale = false}), cv::Size(256, 192));
  EXPECT_EQ(working_size({1920, 1440}, {.long_side_px = 0, .upscale = true}), cv::Size(1920, 1440));
}

TEST(WorkingSize, ScaledCameraProjectsWherePixelsWentInTheResize) {
  Camera camera;
  camera.fx = 1500, camera.fy = 1490, camera.cx = 959.5, camera.cy = 719.5;
  camera.width = 1920, camera.height = 1440, camera.known = true;
  const cv::Size from(1920, 1440), to(640, 480);
  const Camera scaled = scale_camera(camera, from, to);
  EXPECT_EQ(scaled.width, 640);
  EXPECT_EQ(scaled.height, 480);
  EXPECT_TRUE(scaled.known);
  // The centre of the image stays the centre: pixel 959.5 of 1920 is 319.5 of 640.
  EXPECT_NEAR(scaled.cx, 319.5, 1e-9);
  EXPECT_NEAR(scaled.cy, 239.5, 1e-9);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.4, -0.3, 2.0), Eigen::Vector3d(-1, 0.5, 3)}) {
    const auto full = project(camera, p);
    const auto small = project(scaled, p);
    ASSERT_TRUE(full && small);
    const Eigen::Vector2d mapped = map_point(*full, from, to);
    EXPECT_NEAR(mapped.x(), small->x(), 1e-9);
    EXPECT_NEAR(mapped.y(), small->y(), 1e-9);
  }
}

TEST(WorkingSize, MappingThereAndBackIsTheIdentityAndBoxesAreClamped) {
  const cv::Size work(640, 427), photo(1024, 683);
  const Eigen::Vector2d p(123.25, 301.5);
  const Eigen::Vector2d back = map_point(map_point(p, work, photo), photo, work);
  EXPECT_NEAR(back.x(), p.x(), 1e-9);
  EXPECT_NEAR(back.y(), p.y(), 1e-9);
  const Box box = map_box({"door", -0.5, 10, 639.5, 426.5, 0.7}, work, photo);
  EXPECT_EQ(box.class_name, "door");
  EXPECT_DOUBLE_EQ(box.score, 0.7);
  EXPECT_DOUBLE_EQ(box.x0, 0);  // (-0.5 + 0.5) * 1.6 - 0.5 = -0.5, clamped
  EXPECT_NEAR(box.y0, 10.5 * 683.0 / 427 - 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(box.x1, 1023.5);
  EXPECT_DOUBLE_EQ(box.y1, 682.5);
}

TEST(ResizeNode, ShrinksEnlargesAndPassesTheWorkingSizeThrough) {
  graph::NodeHarness node(node_registry(), "image.resize", "{long_side_px: 640}");
  const testing::DoorScene scene = testing::door_scene(1920, 1440, 0.4, 2);
  node.feed("image", share(scene.bgr)).run();
  const cv::Mat& small = node.output<Image>("image")->mat;
  EXPECT_EQ(small.size(), cv::Size(640, 480));
  EXPECT_EQ(small.type(), CV_8UC3);
  // INTER_AREA: a 3x3 block mean, so the leaf's grey level survives (no ringing, no aliasing).
  const cv::Rect leaf_small(
      cv::Rect2d(scene.door.x / 3, scene.door.y / 3, scene.door.width / 3, scene.door.height / 3));
  const cv::Rect inner(leaf_small.x + 5, leaf_small.y + 5, leaf_small.width - 10,
                       leaf_small.height - 10);
  const cv::Rect inner_full(inner.x * 3, inner.y * 3, inner.width * 3, inner.height * 3);
  EXPECT_NEAR(cv::mean(small(inner))[1], cv::mean(scene.bgr(inner_full))[1], 0.5);
  // Unconnected camera: an unknown one comes out (2D-only nodes accept it).
  EXPECT_FALSE(node.output<Camera>("camera")->known);

  const auto exact = share(testing::blank_image(480, 640));
  graph::NodeHarness same(node_registry(), "image.resize");
  same.feed("image", exact).run();
  EXPECT_EQ(same.output<Image>("image").get(), exact.get());  // no copy at the working size

  graph::NodeHarness up(node_registry(), "image.resize");
  up.feed("image", share(testing::blank_image(256, 192))).run();
  EXPECT_EQ(up.output<Image>("image")->mat.size(), cv::Size(640, 480));
  graph::NodeHarness as_is(node_registry(), "image.resize", "{upscale: false}");
  as_is.feed("image", share(testing::blank_image(256, 192))).run();
  EXPECT_EQ(as_is.output<Image>("image")->mat.size(), cv::Size(256, 192));
}

TEST(ResizeNode, ScalesTheCameraItIsGiven) {
  Camera camera;
  camera.fx = camera.fy = 800, camera.cx = 511.5, camera.cy = 383.5;
  camera.width = 1024, camera.height = 768, camera.known = true;
  graph::NodeHarness node(node_registry(), "image.resize", "{long_side_px: 512}");
  node.feed("image", share(testing::blank_image(1024, 768)))
      .feed("camera", std::make_shared<const Camera>(camera))
      .run();
  const Camera& scaled = *node.output<Camera>("camera");
  EXPECT_TRUE(scaled.known);
  EXPECT_DOUBLE_EQ(scaled.fx, 400);
  EXPECT_DOUBLE_EQ(scaled.fy, 400);
  EXPECT_DOUBLE_EQ(scaled.cx, 255.5);
  EXPECT_DOUBLE_EQ(scaled.cy, 191.5);
  EXPECT_EQ(scaled.width, 512);
  EXPECT_EQ(scaled.height, 384);
}

TEST(ResizeNode, BadInputAndParametersAreErrors) {
  graph::NodeHarness node(node_registry(), "image.resize");
  node.feed("image", share(cv::Mat()));
  EXPECT_THROW(node.run(), graph::NodeError);
  EXPECT_THROW(graph::NodeHarness(node_registry(), "image.resize", "{long_side_px: 8}"),
               std::exception);
}

TEST(MapToInputNode, MapsBoxesPairsSegmentsAndEdgesIntoTheInputPixels) {
  graph::NodeHarness node(node_registry(), "image.map_to_input");
  cv::Mat edges(480, 640, CV_8UC1, cv::Scalar(0));
  edges.at<std::uint8_t>(100, 200) = 255;
  const Segment2D left{{100, 50}, {101, 400}}, right{{300, 52}, {300, 401}};
  node.feed("input", share(testing::blank_image(1920, 1440)))
      .feed("working", share(testing::blank_image(640, 480)))
      .feed("boxes", std::make_shared<const Boxes>(Boxes{{"door", 100, 50, 300, 401, 0.9}}))
      .feed(
          "candidates",
          std::make_shared<const DoorCandidates2D>(DoorCandidates2D{
              {.left = left, .right = right, .top = Segment2D{{100, 50}, {300, 52}}, .score = 1}}))
      .feed("segments", std::make_shared<const Segments2D>(Segments2D{left}))
      .feed("edges", share(edges))
      .run();
  const Boxes& boxes = *node.output<Boxes>("boxes");
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(boxes[0].x0, 301);  // (100 + 0.5) * 3 - 0.5
  EXPECT_DOUBLE_EQ(boxes[0].y1, 1204);
  const DoorCandidates2D& pairs = *node.output<DoorCandidates2D>("candidates");
  ASSERT_EQ(pairs.size(), 1u);
  ASSERT_TRUE(pairs[0].top.has_value());
  EXPECT_DOUBLE_EQ(pairs[0].right.a.x(), 901);
  EXPECT_DOUBLE_EQ(pairs[0].top->b.y(), 157);
  EXPECT_EQ(node.output<Segments2D>("segments")->size(), 1u);
  const cv::Mat& big = node.output<Image>("edges")->mat;
  ASSERT_EQ(big.size(), cv::Size(1920, 1440));
  EXPECT_EQ(cv::countNonZero(big), 9);  // one working pixel is a 3 x 3 block
  EXPECT_EQ(big.at<std::uint8_t>(301, 601), 255);
}

TEST(MapToInputNode, UnconnectedInputsGiveEmptyOutputsAndEmptyImagesAreErrors) {
  graph::NodeHarness node(node_registry(), "image.map_to_input");
  node.feed("input", share(testing::blank_image(64, 48)))
      .feed("working", share(testing::blank_image(64, 48)))
      .run();
  EXPECT_TRUE(node.output<Boxes>("boxes")->empty());
  EXPECT_TRUE(node.output<DoorCandidates2D>("candidates")->empty());
  EXPECT_TRUE(node.output<Image>("edges")->mat.empty());
  graph::NodeHarness bad(node_registry(), "image.map_to_input");
  bad.feed("input", share(cv::Mat())).feed("working", share(testing::blank_image(64, 48)));
  EXPECT_THROW(bad.run(), graph::NodeError);
  graph::NodeHarness wrong(node_registry(), "image.map_to_input");
  wrong.feed("input", share(testing::blank_image(128, 96)))
      .feed("working", share(testing::blank_image(64, 48)))
      .feed("edges", share(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))));
  EXPECT_THROW(wrong.run(), graph::NodeError);
}

}  // namespace
}  // namespace lintel::image
