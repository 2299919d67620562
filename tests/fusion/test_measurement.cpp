// lintel::fusion::measure_door (Kalman thesis 2.4) on ray-cast door scenes (rgbd_fixtures):
// centre, normal, width, height and handle against the scene's truth, the closed-door size
// with and without the leaf-edge search, skipped frames and bad input.
//
// Tolerances. At 2.5 m one pixel is 5.4 mm on the leaf and the axial noise of the fixtures is
// sigma = 9.6 mm per pixel. An edge found on the depth step is off by at most ~1 px (the step
// lies between two pixel centres; the column median over ~100 rows keeps the 3.5 cm casing
// step far above the noise, 9.6 mm * 1.25 / sqrt(100) ~ 1.2 mm), so width and height are
// good to 2 px ~ 1.1 cm; we allow 2 cm. The plane comes from ~4000 voxel centroids: its
// normal is good to well under a degree; we allow 2 deg. The centre moves with the edges
// (half their error) and along the normal by the plane offset (< 2 mm): 1.5 cm.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "nodes/fusion/door_measurement.hpp"
#include "tests/fusion/rgbd_fixtures.hpp"

namespace lintel::fusion {
namespace {

using testing::DoorScene;
using testing::render_door;
using testing::RenderedDoor;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * kRadToDeg;
}

DoorMeasurement measure(const RenderedDoor& scene, const Box& box,
                        const MeasurementParams& params = {}, bool with_handle = true) {
  std::string why;
  const auto m = measure_door(scene.depth, scene.camera, box,
                              with_handle ? &scene.handle_box : nullptr, params, &why);
  EXPECT_TRUE(m.has_value()) << why;
  return m.value_or(DoorMeasurement{});
}

void expect_door(const RenderedDoor& scene, const DoorMeasurement& m, double size_tol,
                 double centre_tol, double normal_tol_deg) {
  EXPECT_NEAR(m.width, scene.width, size_tol);
  EXPECT_NEAR(m.height, scene.height, size_tol);
  EXPECT_LT((m.center - scene.center).norm(), centre_tol)
      << "centre " << m.center.transpose() << " truth " << scene.center.transpose();
  EXPECT_LT(angle_deg(m.normal, scene.normal), normal_tol_deg);
  EXPECT_LT(m.normal.dot(m.center), 0.0) << "normal must point towards the camera";
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((m.corners[static_cast<std::size_t>(i)] - scene.corners[static_cast<std::size_t>(i)])
                  .norm(),
              2 * size_tol)
        << "corner " << i;
}

TEST(MeasureDoor, ClosedDoorFrontalWithTightBox) {
  const RenderedDoor scene = render_door(DoorScene{});
  const DoorMeasurement m = measure(scene, scene.door_box);
  expect_door(scene, m, 0.02, 0.015, 2.0);
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(m.edges_found, 4);
  EXPECT_NEAR(m.range, scene.center.norm(), 0.015);
  EXPECT_GT(m.inlier_fraction, 0.5);
}

// A detector box 8% too large on each side: wall and casing enter the crop. The inset leaf
// sits 2 cm behind the wall face, so RANSAC (1.5 cm) and the outlier removal keep most of the
// wall out; both the plain extent and the edge search stay near the truth.
TEST(MeasureDoor, ClosedDoorLooseBox) {
  const RenderedDoor scene = render_door(DoorScene{});
  const Box loose =
      testing::grow_box(scene.door_box, 0.08, scene.camera.width, scene.camera.height);
  const DoorMeasurement refined = measure(scene, loose);
  expect_door(scene, refined, 0.02, 0.015, 2.0);
  EXPECT_EQ(refined.edges_found, 4);
}

// The thesis's closed-door case (3.9.2): a leaf flush with the wall face shares its plane, so
// the plain extent of the plane's points runs out to the loose box's sides (width error = the
// box's excess, ~2 x 8% of 0.89 m); the edge search stops at the casing standing 1.5 cm proud.
TEST(MeasureDoor, FlushLeafCoplanarWithTheWallNeedsTheEdgeSearch) {
  DoorScene s;
  s.inset = 0.0;
  const RenderedDoor scene = render_door(s);
  const Box loose =
      testing::grow_box(scene.door_box, 0.08, scene.camera.width, scene.camera.height);
  const DoorMeasurement refined = measure(scene, loose);
  expect_door(scene, refined, 0.02, 0.015, 2.0);
  MeasurementParams plain;
  plain.refine_edges = false;
  const DoorMeasurement extent = measure(scene, loose, plain);
  std::cout << "flush leaf, loose box, 2.5 m: plain width/height error "
            << extent.width - scene.width << " / " << extent.height - scene.height << " m, edges "
            << refined.width - scene.width << " / " << refined.height - scene.height << " m\n";
  EXPECT_GT(extent.width - scene.width, 0.08);  // most of the 2 x 7 cm box excess, at least
}

TEST(MeasureDoor, ObliqueViewFromTheSide) {
  DoorScene s;
  s.camera_x = -1.2;  // about 26 degrees off the door's axis
  s.distance = 2.5;
  s.look_x = 0.0;
  const RenderedDoor scene = render_door(s);
  const DoorMeasurement m = measure(scene, scene.door_box);
  expect_door(scene, m, 0.02, 0.015, 2.0);
}

TEST(MeasureDoor, FarDoorStaysWithinFiveCentimetres) {
  DoorScene s;
  s.distance = 3.2;  // sigma 16 mm per pixel, 7 mm per pixel on the leaf
  const RenderedDoor scene = render_door(s);
  const DoorMeasurement m = measure(scene, testing::grow_box(scene.door_box, 0.05, 640, 480));
  expect_door(scene, m, 0.05, 0.03, 3.0);
}

TEST(MeasureDoor, AjarDoorNormalFollowsTheLeaf) {
  DoorScene s;
  s.angle_deg = 25;
  const RenderedDoor scene = render_door(s);
  const DoorMeasurement m = measure(scene, scene.door_box);
  expect_door(scene, m, 0.03, 0.02, 2.0);
}

TEST(MeasureDoor, HandleCentreFromThePointsInFrontOfTheLeaf) {
  DoorScene s;
  s.distance = 1.8;
  const RenderedDoor scene = render_door(s);
  ASSERT_TRUE(scene.handle_visible);
  const DoorMeasurement m = measure(scene, scene.door_box);
  ASSERT_TRUE(m.handle.has_value());
  EXPECT_FALSE(m.handle_on_plane);
  // The plate's face is 2 cm tall, 12 cm wide: the median of its points sits at its centre to
  // within the per-pixel noise (5 mm at 1.8 m); 1 cm per axis.
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_NEAR((*m.handle)[axis], scene.handle[axis], 0.01) << axis;
}

TEST(MeasureDoor, HandleBoxWithoutPointsFallsBackToTheLeafPlane) {
  DoorScene s;
  s.handle = false;
  const RenderedDoor scene = render_door(s);
  Box handle = scene.door_box;  // a box on the bare leaf, right of the middle
  handle.class_name = "handle";
  handle.x0 = 0.5 * (scene.door_box.x0 + scene.door_box.x1) + 20;
  handle.x1 = handle.x0 + 20;
  handle.y0 = 0.5 * (scene.door_box.y0 + scene.door_box.y1);
  handle.y1 = handle.y0 + 6;
  const auto m =
      measure_door(scene.depth, scene.camera, scene.door_box, &handle, MeasurementParams{});
  ASSERT_TRUE(m && m->handle);
  EXPECT_TRUE(m->handle_on_plane);
  EXPECT_NEAR(m->normal.dot(*m->handle - m->center), 0.0, 1e-6);
}

// A passer-by (sim-sized cylinder, r = 0.25 m) 1 m in front of the leaf, hiding its hinge
// half: the plane is still the leaf's, and the edges away from the person still hold.
TEST(MeasureDoor, PasserByHidingHalfTheLeafLeavesThePlane) {
  DoorScene s;
  s.occluder = DoorScene::Occluder{-0.3, 1.0, 0.25, 1.75};
  const RenderedDoor scene = render_door(s);
  const DoorMeasurement m = measure(scene, scene.door_box, {}, false);
  EXPECT_LT(angle_deg(m.normal, scene.normal), 2.0);
  EXPECT_NEAR(m.normal.dot(m.center - scene.center), 0.0, 0.01);
  EXPECT_GT(m.range, 2.0);  // the leaf, not the person at 1.3 m
}

// Clutter in the box (depth returns spread over 0.5-5 m, no dominant plane): the frame is
// skipped with the inlier count in the reason (thesis 2.4.2's "too few inliers").
TEST(MeasureDoor, NoDominantPlaneSkipsTheFrame) {
  RenderedDoor scene = render_door(DoorScene{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> depth(0.5f, 5.0f);
  const Box& b = scene.door_box;
  for (int v = static_cast<int>(b.y0); v < static_cast<int>(b.y1); ++v)
    for (int u = static_cast<int>(b.x0); u < static_cast<int>(b.x1); ++u)
      scene.depth.metres.at<float>(v, u) = depth(rng);
  std::string why;
  const auto m =
      measure_door(scene.depth, scene.camera, scene.door_box, nullptr, MeasurementParams{}, &why);
  EXPECT_FALSE(m.has_value());
  EXPECT_NE(why.find("on the plane"), std::string::npos) << why;
}

TEST(MeasureDoor, DoorLeavingTheImageIsIncomplete) {
  DoorScene s;
  s.distance = 1.2;  // the leaf's top and bottom leave the image
  const RenderedDoor scene = render_door(s);
  const auto m =
      measure_door(scene.depth, scene.camera, scene.door_box, nullptr, MeasurementParams{});
  ASSERT_TRUE(m.has_value());
  EXPECT_FALSE(m->complete);
  EXPECT_LT(m->height, scene.height);
  EXPECT_NEAR(m->width, scene.width, 0.02);  // the sides are still in view
}

TEST(MeasureDoor, EmptyNanAndMismatchedDepthAreRefused) {
  const RenderedDoor scene = render_door(DoorScene{});
  std::string why;
  EXPECT_FALSE(measure_door(Depth{}, scene.camera, scene.door_box, nullptr, {}, &why));
  EXPECT_NE(why.find("empty"), std::string::npos) << why;

  Depth nan{cv::Mat(scene.depth.metres.size(), CV_32FC1,
                    cv::Scalar(std::numeric_limits<float>::quiet_NaN()))};
  why.clear();
  EXPECT_FALSE(measure_door(nan, scene.camera, scene.door_box, nullptr, {}, &why));
  EXPECT_NE(why.find("voxels"), std::string::npos) << why;

  Camera small = scene.camera;
  small.width = 320;
  why.clear();
  EXPECT_FALSE(measure_door(scene.depth, small, scene.door_box, nullptr, {}, &why));
  EXPECT_NE(why.find("320"), std::string::npos) << why;

  Camera unknown = scene.camera;
  unknown.known = false;
  EXPECT_FALSE(measure_door(scene.depth, unknown, scene.door_box, nullptr, {}));

  Box outside = scene.door_box;
  outside.x0 = 700, outside.x1 = 800;  // entirely right of the image
  EXPECT_FALSE(measure_door(scene.depth, scene.camera, outside, nullptr, {}));
  Box nan_box = scene.door_box;
  nan_box.x0 = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(measure_door(scene.depth, scene.camera, nan_box, nullptr, {}));
}

}  // namespace
}  // namespace lintel::fusion
