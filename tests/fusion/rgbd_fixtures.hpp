// Synthetic RGB-D door scenes for the fusion tests: a small ray-caster over rectangles (a wall
// with a door opening, a casing standing proud of it, a leaf inset behind the wall face and
// hinged on its left, the jambs, the floor, a lever plate, an optional person-sized occluder)
// rendering a depth image with the axial noise of a structured-light sensor,
// sigma(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2 (Nguyen et al. 2012; the Kalman thesis's
// measurement-noise model, 2.5.3). The truth comes back in the camera optical frame.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"

namespace lintel::testing {

// The scene in the wall frame: x along the wall (right seen from the front), y up, z out of the
// wall face towards the viewer; the floor is y = 0, the wall face z = 0, the opening centred on
// x = 0.
struct DoorScene {
  double leaf_width = 0.89, leaf_height = 2.03;
  double gap = 0.005;                                // leaf to opening, sides and top
  double inset = 0.02;                               // leaf face behind the wall face
  double casing_width = 0.07, casing_depth = 0.015;  // 0 width: no casing
  double angle_deg = 0;  // leaf opening angle about its left (hinge) edge, away from the viewer
  bool handle = true;
  double handle_height = 1.0, handle_from_latch = 0.07, handle_offset = 0.06;  // lever plate
  // Camera: at (x, height, distance) in the wall frame, looking at (look_x, look_height, 0).
  double camera_x = 0, camera_height = 1.0, distance = 2.5, look_x = 0, look_height = 1.0;
  int width = 640, height = 480;
  double fx = 460, fy = 460;
  bool noise = true;
  std::uint32_t seed = 1;
  // A person-sized occluder: an upright cylinder standing on the floor at (x, z).
  struct Occluder {
    double x, z, radius, height;
  };
  std::optional<Occluder> occluder;
};

struct RenderedDoor {
  Depth depth;
  Camera camera;             // known, T_base_camera = T_wall_camera
  Box door_box, handle_box;  // tight boxes of the visible leaf / lever plate (pixel boundaries)
  bool handle_visible = false;
  // Truth in the camera frame.
  Eigen::Vector3d center, normal, handle;  // normal towards the camera
  std::array<Eigen::Vector3d, 4> corners;  // top-left, top-right, bottom-right, bottom-left
  double width = 0, height = 0;
  Eigen::Isometry3d T_wall_camera = Eigen::Isometry3d::Identity();
};

// The axial noise sigma of the fixtures at depth z (m).
double axial_sigma(double z);

RenderedDoor render_door(const DoorScene& scene);

// `box` grown by `fraction` of its size on each side, clipped to the image.
Box grow_box(const Box& box, double fraction, int width, int height);

}  // namespace lintel::testing
