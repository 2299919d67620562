// image.handle_grow (DRC poster, section D) on drawn doors whose handle position is known.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/image/handle_region.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;

// A brown, grain-textured door (x 200-440, y 40-460) on a grey wall, with a light-grey lever
// (x 395-425, y 246-254) on the right, the latch side of a door hinged on the left.
struct DrawnDoor {
  cv::Mat image;
  DoorCandidate2D candidate;
  cv::Rect lever{395, 246, 30, 8};
};

DrawnDoor drawn_door(bool with_centre_stain = false) {
  DrawnDoor door;
  door.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(150, 150, 150));
  cv::rectangle(door.image, cv::Rect(200, 40, 240, 420), cv::Scalar(60, 90, 120), cv::FILLED);
  std::mt19937 rng(3);
  std::normal_distribution<double> grain(0.0, 6.0);
  for (int y = 40; y < 460; ++y)
    for (int x = 200; x < 440; ++x) {
      const double g = grain(rng);
      cv::Vec3b& p = door.image.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<std::uint8_t>(p[c] + g);
    }
  cv::rectangle(door.image, door.lever, cv::Scalar(200, 200, 205), cv::FILLED);
  if (with_centre_stain)  // dark stain in the door's middle, lower than the lever
    cv::circle(door.image, cv::Point(320, 300), 8, cv::Scalar(20, 20, 20), cv::FILLED);
  door.candidate.left = {Eigen::Vector2d(200, 40), Eigen::Vector2d(200, 459)};
  door.candidate.right = {Eigen::Vector2d(439, 40), Eigen::Vector2d(439, 459)};
  return door;
}

double overlap(const cv::Rect& a, const cv::Rect& b) {
  return static_cast<double>((a & b).area()) / static_cast<double>((a | b).area());
}

TEST(HandleGrow, FindsTheLeverOnTheLatchSideAndIgnoresTheDoorCentre) {
  const DrawnDoor door = drawn_door(/*with_centre_stain=*/true);
  for (const std::string hinge : {"left", "unknown"}) {
    image::HandleOptions options;
    options.hinge_side = hinge;
    const auto blob = image::find_handle_blob(door.image, door.candidate, options);
    ASSERT_TRUE(blob) << hinge;
    EXPECT_GT(overlap(blob->box, door.lever), 0.8) << hinge << ": " << blob->box;
    EXPECT_TRUE(blob->on_right);
    EXPECT_GT(blob->score, 0.9);  // the lever is > 3 σ from the door's colour
  }
  image::HandleOptions wrong_side;
  wrong_side.hinge_side = "right";  // latch on the left: nothing there
  EXPECT_FALSE(image::find_handle_blob(door.image, door.candidate, wrong_side));
}

TEST(HandleGrow, ABlobOutsideTheHandleHeightBandIsNotAHandle) {
  DrawnDoor door = drawn_door();
  door.image(door.lever).setTo(cv::Scalar(60, 90, 120));  // remove the lever
  cv::rectangle(door.image, cv::Rect(400, 420, 20, 8), cv::Scalar(200, 200, 205), cv::FILLED);
  EXPECT_FALSE(image::find_handle_blob(door.image, door.candidate, {}));
}

TEST(HandleGrow, PlacesTheHandleIn3DFromStereoPointsOrTheDoorPlane) {
  const DrawnDoor door = drawn_door();
  // Camera at the base origin looking along base x; a door plane 2 m ahead.
  Camera camera;
  camera.fx = camera.fy = 400;
  camera.cx = 319.5;
  camera.cy = 239.5;
  camera.width = 640;
  camera.height = 480;
  camera.known = true;
  camera.T_base_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Door door_3d;
  door_3d.center = {2, 0, 0};
  door_3d.normal = {-1, 0, 0};
  cv::Mat points(480, 640, CV_32FC3, cv::Scalar(0, 0, 0));
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x) {
      const float z = door.lever.contains({x, y}) ? 1.94f : 2.0f;  // lever 6 cm proud
      points.at<cv::Vec3f>(y, x) = cv::Vec3f(static_cast<float>((x - 319.5) / 400.0 * z),
                                             static_cast<float>((y - 239.5) / 400.0 * z), z);
    }
  NodeHarness node(node_registry(), "image.handle_grow", "{hinge_side: left}");
  node.feed("image", std::make_shared<const Image>(Image{door.image}));
  node.feed("candidates",
            std::make_shared<const DoorCandidates2D>(DoorCandidates2D{door.candidate}));
  node.feed("doors", std::make_shared<const Doors>(Doors{door_3d}));
  node.feed("disparity", std::make_shared<const Disparity>(Disparity{cv::Mat(), points}));
  node.feed("camera", std::make_shared<const Camera>(camera));
  node.run();
  const auto handles = node.output<Handles>("handles");
  ASSERT_EQ(handles->size(), 1u);
  // Lever centre pixel (409.5, 249.5) at 1.94 m (ring pixels at 2.0 m pull the median
  // by < 3 cm): base x forward, y left, z up.
  const Eigen::Vector3d expected(1.94, -(409.5 - 319.5) / 400.0 * 1.94,
                                 -(249.5 - 239.5) / 400.0 * 1.94);
  EXPECT_LT(((*handles)[0].position - expected).norm(), 0.03) << (*handles)[0].position.transpose();
  EXPECT_NEAR((*handles)[0].axis.norm(), 1.0, 1e-9);
  EXPECT_NEAR(std::abs((*handles)[0].axis.y()), 1.0, 1e-9);  // lever: along the door
  const auto doors = node.output<Doors>("doors");
  ASSERT_TRUE((*doors)[0].handle);
  const auto boxes = node.output<Boxes>("boxes");
  ASSERT_EQ(boxes->size(), 1u);
  EXPECT_EQ((*boxes)[0].class_name, "handle");

  // No stereo points: the ray through the blob's centre meets the door plane at 2 m.
  NodeHarness plane_only(node_registry(), "image.handle_grow", "{hinge_side: left}");
  plane_only.feed("image", std::make_shared<const Image>(Image{door.image}));
  plane_only.feed("candidates",
                  std::make_shared<const DoorCandidates2D>(DoorCandidates2D{door.candidate}));
  plane_only.feed("doors", std::make_shared<const Doors>(Doors{door_3d}));
  plane_only.feed("camera", std::make_shared<const Camera>(camera));
  plane_only.run();
  const auto on_plane = plane_only.output<Handles>("handles");
  ASSERT_EQ(on_plane->size(), 1u);
  EXPECT_NEAR((*on_plane)[0].position.x(), 2.0, 1e-6);
  EXPECT_NEAR((*on_plane)[0].position.y(), -(409.5 - 319.5) / 400.0 * 2.0, 0.01);
}

TEST(HandleGrow, MisalignedDoorsAndEmptyImagesAreErrors) {
  const DrawnDoor door = drawn_door();
  NodeHarness node(node_registry(), "image.handle_grow", "{}");
  node.feed("image", std::make_shared<const Image>(Image{door.image}));
  node.feed("candidates",
            std::make_shared<const DoorCandidates2D>(DoorCandidates2D{door.candidate}));
  node.feed("doors", std::make_shared<const Doors>(Doors{}));
  EXPECT_THROW(node.run(), graph::NodeError);
  NodeHarness empty(node_registry(), "image.handle_grow", "{}");
  empty.feed("image", std::make_shared<const Image>(Image{}));
  empty.feed("candidates", std::make_shared<const DoorCandidates2D>());
  EXPECT_THROW(empty.run(), graph::NodeError);
}

TEST(MergeBoxes, JoinsTheBoxesOfSeveralStagesInInputOrder) {
  NodeHarness merge(node_registry(), "image.merge_boxes", "{}");
  merge.feed("a", std::make_shared<const Boxes>(Boxes{{"door", 0, 0, 10, 20, 0.5}}));
  merge.feed("b", std::make_shared<const Boxes>(
                      Boxes{{"handle", 1, 2, 3, 4, 0.9}, {"handle", 5, 6, 7, 8, 0.1}}));
  merge.run();
  const auto all = merge.output<Boxes>("boxes");
  ASSERT_EQ(all->size(), 3u);
  EXPECT_EQ((*all)[0].class_name, "door");
  EXPECT_EQ((*all)[2].x0, 5);
}

}  // namespace
}  // namespace lintel
