// stereo.disparity on synthetic rectified pairs with a known shift: the depth must come out
// within SGBM's 1/16-px quantisation, at full and half resolution; and its input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "graph/testing.hpp"
#include "stereo_scenes.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::stereo {
namespace {

using graph::NodeHarness;
using lintel::testing::node_registry;
using testing::atlas_rig;
using testing::share;

// A textured left image and the right image of a fronto-parallel plane at disparity `shift`:
// a left pixel u sees what the right camera sees at u - shift.
std::pair<Image, Image> shifted_pair(int shift, int width = 640, int height = 480) {
  cv::Mat texture(height, width + shift, CV_8UC1);
  cv::RNG rng(7);
  cv::Mat small(height / 4 + 1, (width + shift) / 4 + 1, CV_8UC1);
  rng.fill(small, cv::RNG::UNIFORM, 0, 255);
  cv::resize(small, texture, texture.size(), 0, 0, cv::INTER_LINEAR);
  Image left{texture(cv::Rect(0, 0, width, height)).clone()};
  Image right{texture(cv::Rect(shift, 0, width, height)).clone()};
  return {left, right};
}

// Median relative error of the valid depths in the matchable part of the image (right of the
// disparity search range), and the share of valid pixels there.
void expect_depth(const Disparity& d, double expected_z, double tolerance_m, int first_column) {
  int valid = 0, total = 0, within = 0;
  for (int v = 20; v < d.points.rows - 20; ++v)
    for (int u = first_column; u < d.points.cols - 20; ++u) {
      ++total;
      const cv::Vec3f p = d.points.at<cv::Vec3f>(v, u);
      if (!std::isfinite(p[2])) continue;
      ++valid;
      within += std::abs(p[2] - expected_z) <= tolerance_m ? 1 : 0;
    }
  EXPECT_GT(valid, 0.9 * total);
  EXPECT_GT(within, 0.98 * valid) << "depth off by more than the quantisation";
}

TEST(StereoDisparity, KnownShiftGivesDepthWithinQuantisation) {
  const StereoCamera rig = atlas_rig();
  const int shift = 16;  // z = fx b / d = 400 * 0.12 / 16 = 3 m
  auto [left, right] = shifted_pair(shift);
  NodeHarness node(node_registry(), "stereo.disparity", "{num_disparities: 64, downscale: 1}");
  node.feed("left", share(left)).feed("right", share(right)).feed("stereo", share(rig));
  node.run();
  const auto d = node.output<Disparity>("disparity");
  ASSERT_EQ(d->disparity.size(), left.mat.size());
  ASSERT_EQ(d->points.type(), CV_32FC3);
  const double z = 3.0;
  // One 1/16-px step of disparity at 16 px is z/256 of depth.
  const double step = z * z / (rig.left.fx * rig.baseline) / 16.0;
  expect_depth(*d, z, step + 1e-4, 64 + 10);
  // X, Y follow the pinhole model at that depth.
  const cv::Vec3f p = d->points.at<cv::Vec3f>(400, 500);
  EXPECT_NEAR(p[0], (500 - rig.left.cx) * p[2] / rig.left.fx, 1e-3);
  EXPECT_NEAR(p[1], (400 - rig.left.cy) * p[2] / rig.left.fy, 1e-3);
}

TEST(StereoDisparity, DownscaledMatchingScalesTheDisparityBack) {
  const StereoCamera rig = atlas_rig();
  const int shift = 40;  // z = 1.2 m; 20 px at half resolution
  auto [left, right] = shifted_pair(shift);
  NodeHarness node(node_registry(), "stereo.disparity", "{num_disparities: 48, downscale: 2}");
  node.feed("left", share(left)).feed("right", share(right)).feed("stereo", share(rig));
  node.run();
  const auto d = node.output<Disparity>("disparity");
  ASSERT_EQ(d->disparity.size(), left.mat.size());
  const double z = 1.2;
  const double step = z * z / (rig.left.fx * rig.baseline) * 2.0 / 16.0;  // 1/16 px at half size
  expect_depth(*d, z, 2 * step, 2 * 48 + 20);
}

TEST(StereoDisparity, RejectsMismatchedOrUncalibratedInput) {
  const StereoCamera rig = atlas_rig();
  auto [left, right] = shifted_pair(16);
  auto run = [&](const Image& l, const Image& r, const StereoCamera& s) {
    NodeHarness node(node_registry(), "stereo.disparity", "{num_disparities: 64}");
    node.feed("left", share(l)).feed("right", share(r)).feed("stereo", share(s));
    node.run();
  };
  Image small_right{right.mat(cv::Rect(0, 0, 320, 240)).clone()};
  EXPECT_THROW(run(left, small_right, rig), graph::NodeError);
  StereoCamera unknown = rig;
  unknown.left.known = false;
  EXPECT_THROW(run(left, right, unknown), graph::NodeError);
  StereoCamera wrong_size = rig;
  wrong_size.left.width = 1280;
  EXPECT_THROW(run(left, right, wrong_size), graph::NodeError);
  StereoCamera no_baseline = rig;
  no_baseline.baseline = 0;
  EXPECT_THROW(run(left, right, no_baseline), graph::NodeError);
  EXPECT_THROW(run(Image{}, right, rig), graph::NodeError);
  EXPECT_THROW(NodeHarness(node_registry(), "stereo.disparity", "{num_disparities: 40}"),
               graph::NodeError);
}

}  // namespace
}  // namespace lintel::stereo
