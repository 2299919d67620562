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
  return door_scene(width, height, door_left_frac, seed, SceneLook{});
}

DoorScene door_scene(int width, int height, double door_left_frac, unsigned seed,
                     const SceneLook& look) {
  cv::RNG rng(seed);
  cv::Mat grey(height, width, CV_32F, cv::Scalar(170));
  const int floor_y = static_cast<int>(0.85 * height);
  grey(cv::Rect(0, floor_y, width, height - floor_y)).setTo(110);
  const cv::Rect2d door(door_left_frac * width, floor_y - 0.62 * height, 0.22 * width,
                        0.62 * height);
  const cv::Rect leaf(
      cv::Point(static_cast<int>(std::lround(door.x)), static_cast<int>(std::lround(door.y))),
      cv::Point(static_cast<int>(std::lround(door.x + door.width)), floor_y));
  grey(leaf).setTo(look.leaf_level);
  for (const double x : look.line_x_frac) {
    const cv::Rect line(static_cast<int>(std::lround(x * width)), static_cast<int>(0.2 * height),
                        std::max(1, static_cast<int>(std::lround(look.line_px))),
                        static_cast<int>(0.6 * height));
    grey(line & cv::Rect(0, 0, width, height)) -= look.line_depth;
  }
  grey += texture(width, height, look.grain_sigma, look.grain_px, rng);
  cv::Mat noise(height, width, CV_32F);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, look.noise_sigma);
  grey += noise;
  cv::Mat grey8, bgr;
  grey.convertTo(grey8, CV_8U);
  cv::Mat channels[] = {grey8 * 0.9, grey8, grey8 * 1.1};  // a slightly warm tint
  cv::merge(channels, 3, bgr);
  return {bgr, cv::Rect2d(leaf.x, leaf.y, leaf.width, leaf.height)};
}

DoorScene resized(const DoorScene& scene, cv::Size size) {
  const bool shrinking = size.area() < scene.bgr.size().area();
  DoorScene out;
  cv::resize(scene.bgr, out.bgr, size, 0, 0, shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  const double sx = static_cast<double>(size.width) / scene.bgr.cols;
  const double sy = static_cast<double>(size.height) / scene.bgr.rows;
  out.door = cv::Rect2d(scene.door.x * sx, scene.door.y * sy, scene.door.width * sx,
                        scene.door.height * sy);
  return out;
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
