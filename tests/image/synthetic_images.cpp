#include "synthetic_images.hpp"

#include <opencv2/imgproc.hpp>

namespace lintel::image::testing {

std::shared_ptr<const Image> share(cv::Mat mat) {
  return std::make_shared<const Image>(Image{std::move(mat)});
}

namespace {

// Smooth random texture: noise blurred to a grain of about `grain_px`, amplitude `sigma`.
cv::Mat texture(int width, int height, double sigma, double grain_px, cv::RNG& rng) {
  cv::Mat noise(height, width, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 1.0);
  cv::GaussianBlur(noise, noise, cv::Size(), grain_px);
  cv::Scalar mean, stddev;
  cv::meanStdDev(noise, mean, stddev);
  return noise * (sigma / std::max(1e-6, stddev[0]));
}

}  // namespace

DoorScene door_scene(int width, int height, double door_left_frac, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat grey(height, width, CV_32F, cv::Scalar(170));
  const int floor_y = static_cast<int>(0.85 * height);
  grey(cv::Rect(0, floor_y, width, height - floor_y)).setTo(110);
  const cv::Rect2d door(door_left_frac * width, floor_y - 0.62 * height, 0.22 * width,
                        0.62 * height);
  const cv::Rect leaf(
      cv::Point(static_cast<int>(std::lround(door.x)), static_cast<int>(std::lround(door.y))),
      cv::Point(static_cast<int>(std::lround(door.x + door.width)), floor_y));
  grey(leaf).setTo(95);
  grey += texture(width, height, 6.0, 2.0, rng);
  cv::Mat noise(height, width, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 3.0);
  grey += noise;
  cv::Mat grey8, bgr;
  grey.convertTo(grey8, CV_8U);
  cv::Mat channels[] = {grey8 * 0.9, grey8, grey8 * 1.1};  // a slightly warm tint
  cv::merge(channels, 3, bgr);
  return {bgr, cv::Rect2d(leaf.x, leaf.y, leaf.width, leaf.height)};
}

cv::Mat blank_image(int width, int height, int level) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(level, level, level));
}

cv::Mat noise_image(int width, int height, double sigma, unsigned seed) {
  cv::RNG rng(seed);
  cv::Mat noise(height, width, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 128.0, sigma);
  cv::Mat grey8, bgr;
  noise.convertTo(grey8, CV_8U);
  cv::cvtColor(grey8, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

}  // namespace lintel::image::testing
