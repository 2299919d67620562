// Hand-made stereo scenes for the stereo node tests: the Atlas-like rig of
// sim/scenarios/stereo_close_range.yaml (640x480, fx 400, b 0.12, 1 m up, looking along base
// +x) and ray-cast point images of upright panels facing the camera (planes x = const).
#pragma once

#include <memory>
#include <vector>

#include "nodes/common/image_types.hpp"

namespace lintel::stereo::testing {

template <class T>
std::shared_ptr<const T> share(T value) {
  return std::make_shared<const T>(std::move(value));
}

StereoCamera atlas_rig();

// A rectangle in the plane x = const (base frame) spanning y0..y1, z0..z1.
struct Panel {
  double x, y0, y1, z0, z1;
};

// First-hit ray cast of the panels, as the points of a Disparity (left optical frame), with
// Gaussian depth noise sigma_m·z² (stereo-like), and the disparity fx·b/z.
Disparity render(const StereoCamera& rig, const std::vector<Panel>& panels, double sigma_m = 0.0,
                 unsigned seed = 1);

// The image segment of the vertical base-frame line at (x, y) from z_bottom to z_top, clipped
// to the image rows (a = upper end).
Segment2D vertical_segment(const StereoCamera& rig, double x, double y, double z_bottom,
                           double z_top);

// A wall at wall_x with a door leaf `width` wide centred at y = centre_y, set back by inset_m,
// 2.05 m tall.
std::vector<Panel> wall_with_door(double wall_x, double width, double centre_y = 0.0,
                                  double inset_m = 0.02);

}  // namespace lintel::stereo::testing
