// image.equalize, image.bilateral and image.canny through graph::NodeHarness: output types,
// known effects on synthetic images, and bad input.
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

cv::Mat run_image_node(const std::string& type, const std::string& params, cv::Mat input,
                       const std::string& out_port = "image") {
  graph::NodeHarness node(node_registry(), type, params);
  node.feed("image", share(std::move(input)));
  node.run();
  return node.output<Image>(out_port)->mat;
}

// A grey step: `low` left of column `step_x`, `high` from it on.
cv::Mat step_image(int width, int height, int step_x, int low, int high) {
  cv::Mat grey(height, width, CV_8UC1, cv::Scalar(low));
  grey.colRange(step_x, width).setTo(high);
  return grey;
}

TEST(Equalize, TurnsBgrIntoGreyAndStretchesContrast) {
  cv::Mat low_contrast(60, 80, CV_8UC3);
  for (int r = 0; r < low_contrast.rows; ++r)
    low_contrast.row(r).setTo(cv::Scalar::all(100 + r / 3));  // 100..119
  const cv::Mat out = run_image_node("image.equalize", "{method: global}", low_contrast);
  ASSERT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(out.size(), low_contrast.size());
  double lo = 0, hi = 0;
  cv::minMaxLoc(out, &lo, &hi);
  EXPECT_GT(hi - lo, 200);
}

TEST(Equalize, ClaheAndNoneKeepSizeAndNoneIsTheGreyImage) {
  const testing::DoorScene scene = testing::door_scene(320, 240);
  const cv::Mat clahe =
      run_image_node("image.equalize", "{method: clahe, clip_limit: 3, tile_grid: 4}", scene.bgr);
  EXPECT_EQ(clahe.type(), CV_8UC1);
  EXPECT_EQ(clahe.size(), scene.bgr.size());
  cv::Mat grey;
  cv::cvtColor(scene.bgr, grey, cv::COLOR_BGR2GRAY);
  const cv::Mat none = run_image_node("image.equalize", "{method: none}", scene.bgr);
  EXPECT_EQ(cv::norm(none, grey, cv::NORM_INF), 0);
  const cv::Mat grey_in = run_image_node("image.equalize", "{method: none}", grey);
  EXPECT_EQ(cv::norm(grey_in, grey, cv::NORM_INF), 0);
}

TEST(Equalize, EmptyOrWrongTypeIsANodeError) {
  EXPECT_THROW(
      {
        try {
          run_image_node("image.equalize", "{}", cv::Mat());
        } catch (const graph::NodeError& e) {
          EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
          throw;
        }
      },
      graph::NodeError);
  EXPECT_THROW(run_image_node("image.equalize", "{}", cv::Mat(10, 10, CV_16UC1, cv::Scalar(3))),
               graph::NodeError);
  EXPECT_THROW(run_image_node("image.equalize", "{}", cv::Mat(10, 10, CV_8UC2, cv::Scalar(3))),
               graph::NodeError);
}

TEST(Bilateral, SmoothsNoiseAndKeepsTheStep) {
  cv::Mat noisy = step_image(120, 80, 60, 80, 160);
  cv::Mat noise(noisy.size(), CV_16S);
  cv::randn(noise, 0, 6);
  cv::Mat noisy16;
  noisy.convertTo(noisy16, CV_16S);
  cv::Mat sum16 = noisy16 + noise;
  sum16.convertTo(noisy, CV_8U);
  const cv::Mat out = run_image_node("image.bilateral", "{}", noisy);
  ASSERT_EQ(out.type(), CV_8UC1);
  cv::Scalar mean_in, sd_in, mean_out, sd_out;
  cv::meanStdDev(noisy(cv::Rect(5, 5, 40, 70)), mean_in, sd_in);
  cv::meanStdDev(out(cv::Rect(5, 5, 40, 70)), mean_out, sd_out);
  EXPECT_LT(sd_out[0], 0.6 * sd_in[0]);
  // The step survives: columns 2 px either side still differ by most of its 80 levels.
  const double left = cv::mean(out.col(57))[0], right = cv::mean(out.col(62))[0];
  EXPECT_GT(right - left, 70);
}

TEST(Bilateral, KeepsBgrAndRejectsEmpty) {
  const cv::Mat out =
      run_image_node("image.bilateral", "{diameter_px: 7}", testing::noise_image(64, 48, 5));
  EXPECT_EQ(out.type(), CV_8UC3);
  EXPECT_THROW(run_image_node("image.bilateral", "{}", cv::Mat()), graph::NodeError);
  EXPECT_THROW(run_image_node("image.bilateral", "{}", cv::Mat(8, 8, CV_32FC1, cv::Scalar(1))),
               graph::NodeError);
}

TEST(Canny, FindsAStepAsOneEdgeColumn) {
  const cv::Mat edges =
      run_image_node("image.canny", "{}", step_image(100, 60, 50, 60, 180), "edges");
  ASSERT_EQ(edges.type(), CV_8UC1);
  // Every row has its edge at the step (column 49 or 50) and nowhere else.
  EXPECT_EQ(cv::countNonZero(edges.colRange(49, 51)), 60);
  EXPECT_EQ(cv::countNonZero(edges), 60);
}

TEST(Canny, BgrInputAndEveryApertureWork) {
  cv::Mat bgr;
  cv::cvtColor(step_image(100, 60, 50, 60, 180), bgr, cv::COLOR_GRAY2BGR);
  for (const char* aperture : {"3", "5", "7"}) {
    const cv::Mat edges =
        run_image_node("image.canny", std::string("{aperture: ") + aperture + "}", bgr, "edges");
    EXPECT_GE(cv::countNonZero(edges.colRange(48, 52)), 55) << "aperture " << aperture;
    EXPECT_LE(cv::countNonZero(edges), 2 * 60) << "aperture " << aperture;
  }
}

TEST(Canny, FixedThresholdsAboveTheStepFindNothing) {
  // A 40-level step gives a Sobel (aperture 3) response of 160: high 400 rejects it, 100 keeps it.
  const cv::Mat step = step_image(100, 60, 50, 100, 140);
  EXPECT_EQ(cv::countNonZero(run_image_node(
                "image.canny", "{automatic: false, low_threshold: 200, high_threshold: 400}", step,
                "edges")),
            0);
  EXPECT_GT(cv::countNonZero(run_image_node(
                "image.canny", "{automatic: false, low_threshold: 50, high_threshold: 100}", step,
                "edges")),
            0);
}

TEST(Canny, AutomaticThresholdsFollowTheNoiseLevel) {
  const CannyParams params;
  const cv::Mat blank(100, 100, CV_8UC1, cv::Scalar(128));
  EXPECT_EQ(cv::countNonZero(canny(blank, params)), 0);
  const CannyThresholds flat = canny_thresholds(blank, params);
  EXPECT_DOUBLE_EQ(flat.high, 4.0 * params.auto_min_contrast);  // the floor
  cv::Mat noisy = testing::noise_image(100, 100, 20);
  cv::cvtColor(noisy, noisy, cv::COLOR_BGR2GRAY);
  const CannyThresholds rough = canny_thresholds(noisy, params);
  EXPECT_GT(rough.high, 3 * flat.high);
  EXPECT_DOUBLE_EQ(rough.low, params.auto_low_ratio * rough.high);
}

TEST(Canny, EmptyImageAndEvenApertureAreNodeErrors) {
  EXPECT_THROW(run_image_node("image.canny", "{}", cv::Mat(), "edges"), graph::NodeError);
  EXPECT_THROW(graph::NodeHarness(node_registry(), "image.canny", "{aperture: 4}"),
               graph::NodeError);
}

}  // namespace
}  // namespace lintel::image
