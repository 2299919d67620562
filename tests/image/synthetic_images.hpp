// Synthetic images with known answers for the image-family tests: a door drawn on a textured
// wall above a floor, and blank and noise images (the node registry is
// tests/nodes/node_test_utils.hpp's).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "graph/registry.hpp"
#include "nodes/common/image_types.hpp"

namespace lintel::image::testing {

// The image as the shared, const packet data nodes receive.
std::shared_ptr<const Image> share(cv::Mat mat);

struct DoorScene {
  cv::Mat bgr;      // CV_8UC3
  cv::Rect2d door;  // the drawn leaf: x0, y0, width, height in pixels
};

// A width x height BGR image: a textured wall, a floor below 85 % of the height and a darker
// door leaf standing on the floor, door.width = 0.22 x width, height = 0.62 x height,
// left edge at `door_left_frac` x width. Grain (texture) and noise are seeded.
DoorScene door_scene(int width, int height, double door_left_frac = 0.4, unsigned seed = 1);

// The look of a scene: grey levels of wall (170), floor (110) and leaf, the wall texture's
// amplitude and grain, and per-pixel sensor noise, in levels and in pixels of the drawn image.
struct SceneLook {
  double leaf_level = 95;
  double grain_sigma = 6, grain_px = 2;
  double noise_sigma = 3;
  // Thin dark vertical lines on the wall (pipes, cables, panel joints): `line_px` wide in the
  // drawn image, `line_depth` levels darker, from 0.2 to 0.8 of the height at these fractions
  // of the width. Fine detail like this exists only at some resolutions of a photo.
  std::vector<double> line_x_frac;
  double line_px = 2, line_depth = 60;
};
DoorScene door_scene(int width, int height, double door_left_frac, unsigned seed,
                     const SceneLook& look);

// The same scene as a photo taken at another resolution: the image resized to `size` with
// cv::INTER_AREA (shrinking; INTER_LINEAR when enlarging) and the door scaled with it.
DoorScene resized(const DoorScene& scene, cv::Size size);

// Uniform grey, and grey with Gaussian noise of `sigma` levels.
cv::Mat blank_image(int width, int height, int level = 128);
cv::Mat noise_image(int width, int height, double sigma, unsigned seed = 1);

}  // namespace lintel::image::testing
