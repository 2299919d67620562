// Re-projective validation (nodes/fusion/reprojection.hpp; Kalman thesis 2.6): corners land on
// the pixels a pinhole camera predicts, a door behind the camera gives no box (not a mirrored
// one), the 180 deg turn of Fig. 3.16 gives none, a door partly behind the camera or partly
// outside the image gives its visible part and reports that the corners left the image.
#include <gtest/gtest.h>

#include "nodes/common/types.hpp"
#include "nodes/fusion/reprojection.hpp"

namespace lintel::fusion {
namespace {

Camera test_camera() {
  Camera c;
  c.fx = c.fy = 500;
  c.cx = 319.5;
  c.cy = 239.5;
  c.width = 640;
  c.height = 480;
  c.known = true;
  // Optical frame in the base frame: z forward (base x), x right (base -y), y down (base -z).
  c.T_base_camera = pose_from_xyz_rpy_deg({0, 0, 1.0, -90, 0, -90});
  return c;
}

// A 0.9 x 2.0 m leaf 3 m ahead of the base, its centre at camera height.
std::array<Eigen::Vector3d, 4> door_ahead(double x = 3.0, double y = 0.0) {
  return {Eigen::Vector3d(x, y + 0.45, 0.0), Eigen::Vector3d(x, y - 0.45, 0.0),
          Eigen::Vector3d(x, y - 0.45, 2.0), Eigen::Vector3d(x, y + 0.45, 2.0)};
}

TEST(Reprojection, CornersLandOnThePinholePixels) {
  const Camera camera = test_camera();
  const Reprojection r = reproject(door_ahead(), camera.T_base_camera, camera);
  ASSERT_TRUE(r.box);
  // u = cx + fx X / Z with X = -y; v = cy + fy Y / Z with Y = -(z - 1).
  EXPECT_NEAR(r.box->x0, 319.5 - 500 * 0.45 / 3, 1e-9);
  EXPECT_NEAR(r.box->x1, 319.5 + 500 * 0.45 / 3, 1e-9);
  EXPECT_NEAR(r.box->y0, 239.5 - 500 * 1.0 / 3, 1e-9);
  EXPECT_NEAR(r.box->y1, 239.5 + 500 * 1.0 / 3, 1e-9);
  EXPECT_EQ(r.box->class_name, "validation");
  EXPECT_TRUE(r.corners_inside);
}

TEST(Reprojection, OdometryMovesTheBox) {
  const Camera camera = test_camera();
  // The robot stepped 1 m towards the door and 0.2 m to its left: the door is 2 m ahead and
  // 0.2 m to the right, so the box grows and moves right.
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.translation() = Eigen::Vector3d(1.0, 0.2, 0.0);
  const Reprojection r = reproject(door_ahead(), T_world_base * camera.T_base_camera, camera);
  ASSERT_TRUE(r.box);
  EXPECT_NEAR(r.box->x0, 319.5 + 500 * (0.2 - 0.45) / 2, 1e-9);
  EXPECT_NEAR(r.box->x1, 319.5 + 500 * (0.2 + 0.45) / 2, 1e-9);
}

TEST(Reprojection, DoorBehindTheCameraGivesNoBox) {
  const Camera camera = test_camera();
  // The same door 3 m behind: its mirror image through the camera centre would project onto
  // the same pixels as a door ahead.
  const Reprojection r = reproject(door_ahead(-3.0), camera.T_base_camera, camera);
  EXPECT_FALSE(r.box);
  EXPECT_FALSE(r.corners_inside);
}

TEST(Reprojection, HalfTurnAwayFromTheDoorGivesNoBox) {
  const Camera camera = test_camera();
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  T_world_base.linear() =
      Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_world_base.translation() = Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_FALSE(reproject(door_ahead(), T_world_base * camera.T_base_camera, camera).box);
  // Turned 90 deg the door is beside the robot: outside the 65 deg field of view, no box either.
  T_world_base.linear() =
      Eigen::AngleAxisd(3.14159265358979323846 / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_FALSE(reproject(door_ahead(), T_world_base * camera.T_base_camera, camera).box);
}

TEST(Reprojection, DoorPartlyBehindTheCameraGivesItsVisiblePart) {
  const Camera camera = test_camera();
  // A leaf along the robot's right side, from 1 m behind to 2 m ahead, 0.6 m to the right.
  const std::array<Eigen::Vector3d, 4> corners{
      Eigen::Vector3d(-1.0, -0.6, 0.0), Eigen::Vector3d(2.0, -0.6, 0.0),
      Eigen::Vector3d(2.0, -0.6, 2.0), Eigen::Vector3d(-1.0, -0.6, 2.0)};
  const Reprojection r = reproject(corners, camera.T_base_camera, camera);
  ASSERT_TRUE(r.box);
  EXPECT_FALSE(r.corners_inside);
  // Its far edge projects at u = cx + fx 0.6 / 2; the part near the camera runs off the right.
  EXPECT_NEAR(r.box->x0, 319.5 + 500 * 0.6 / 2, 1e-6);
  EXPECT_DOUBLE_EQ(r.box->x1, 640.0);
  // Every clipped vertex is in front of the near plane.
  const auto clipped = clip_near(
      {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 2)}, 0.05);
  for (const auto& p : clipped) EXPECT_GE(p.z(), 0.05 - 1e-12);
  EXPECT_EQ(clipped.size(), 4u);
}

TEST(Reprojection, NearDoorLeavesTheImageButKeepsAClippedBox) {
  const Camera camera = test_camera();
  const Reprojection r = reproject(door_ahead(0.6), camera.T_base_camera, camera);
  ASSERT_TRUE(r.box);
  EXPECT_FALSE(r.corners_inside);
  EXPECT_DOUBLE_EQ(r.box->y0, 0.0);
  EXPECT_DOUBLE_EQ(r.box->y1, 480.0);
}

}  // namespace
}  // namespace lintel::fusion
