// io.overlay_sink: pictures per frame with what the image stages found drawn in place.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;
using testing::quoted;
using testing::TempDir;

std::vector<std::filesystem::path> files_in(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::shared_ptr<const Image> grey_image() {
  return std::make_shared<const Image>(Image{cv::Mat(120, 160, CV_8UC1, cv::Scalar(128))});
}

TEST(OverlaySink, DrawsPairsBoxesAndProjectedDoorsIntoOnePicturePerFrame) {
  TempDir dir;
  NodeHarness overlay(node_registry(), "io.overlay_sink", "{path: " + quoted(dir.path()) + "}");
  overlay.feed("image", grey_image());
  DoorCandidates2D candidates(1);
  candidates[0].left = {Eigen::Vector2d(40, 10), Eigen::Vector2d(40, 110)};
  candidates[0].right = {Eigen::Vector2d(100, 10), Eigen::Vector2d(100, 110)};
  overlay.feed("candidates", std::make_shared<const DoorCandidates2D>(candidates));
  overlay.feed("boxes", std::make_shared<const Boxes>(Boxes{{"handle", 120, 50, 140, 60, 0.9}}));
  // A door 2 m ahead of a camera at the base origin looking along base x (optical frame).
  Camera camera;
  camera.fx = camera.fy = 100;
  camera.cx = 79.5;
  camera.cy = 59.5;
  camera.width = 160;
  camera.height = 120;
  camera.known = true;
  camera.T_base_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Door door;
  door.center = {2, 0, 0};
  door.corners = {{2, 0.4, -0.5}, {2, -0.4, -0.5}, {2, -0.4, 0.5}, {2, 0.4, 0.5}};
  overlay.feed("doors", std::make_shared<const Doors>(Doors{door}));
  overlay.feed("camera", std::make_shared<const Camera>(camera));
  graph::FrameInfo frame;
  frame.frame = 7;
  frame.source = "left/000007.png";
  overlay.run(frame);

  const auto files = files_in(dir.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0].filename(), "000007_left_000007.png");
  const cv::Mat picture = cv::imread(files[0].string());
  ASSERT_EQ(picture.size(), cv::Size(160, 120));
  EXPECT_EQ(picture.at<cv::Vec3b>(60, 40), cv::Vec3b(0, 200, 0));   // left edge, green
  EXPECT_EQ(picture.at<cv::Vec3b>(50, 135), cv::Vec3b(0, 0, 255));  // handle box top, red
  // Door corner (2, 0.4, 0.5) m -> pixel (79.5 - 20, 59.5 - 25): on the orange polygon.
  const cv::Vec3b corner_edge = picture.at<cv::Vec3b>(35, 70);
  EXPECT_EQ(corner_edge, cv::Vec3b(0, 140, 255));
}

TEST(OverlaySink, AnEmptyPathSwitchesItOffAndEveryNSkipsFrames) {
  TempDir dir;
  NodeHarness off(node_registry(), "io.overlay_sink", "{}");
  off.feed("image", grey_image());
  off.run();
  NodeHarness sparse(node_registry(), "io.overlay_sink",
                     "{path: " + quoted(dir.path()) + ", every_n: 2, format: jpg}");
  sparse.feed("image", grey_image());
  for (std::uint64_t seq = 0; seq < 5; ++seq) {
    graph::FrameInfo frame;
    frame.seq = seq;
    frame.frame = static_cast<std::int64_t>(seq);
    sparse.run(frame);
  }
  const auto files = files_in(dir.path());
  ASSERT_EQ(files.size(), 3u);  // frames 0, 2, 4
  EXPECT_EQ(files[2].filename(), "000004.jpg");
}

TEST(OverlaySink, EdgesOfAnotherSizeAreAnError) {
  TempDir dir;
  NodeHarness overlay(node_registry(), "io.overlay_sink", "{path: " + quoted(dir.path()) + "}");
  overlay.feed("image", grey_image());
  overlay.feed("edges",
               std::make_shared<const Image>(Image{cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))}));
  try {
    overlay.run();
    FAIL() << "expected an error";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("10x10"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(files_in(dir.path()).empty());
}

}  // namespace
}  // namespace lintel
