// Algorithm 1 end to end on ray-cast scenes with known doorways (scene_cloud.hpp): wall fit,
// accepted and rejected openings (paper section III and its partly-open-door extension), and
// the PCL baseline finding the same doorways.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <random>

#include "nodes/doorway/cloud_points.hpp"
#include "nodes/doorway/doorway_detector.hpp"
#include "nodes/doorway/pcl_baseline.hpp"
#include "scene_cloud.hpp"

namespace lintel::doorway {
namespace {

using testing::Camera;
using testing::SceneBox;

// Tolerances: the scenes have 3 mm range noise and 6 mm point spacing on the wall at 3 m
// (3 m / 525 px); a gap end is the last stripe point before it, so each end is found to a
// point spacing, and the fitted plane adds ~1 cm: 3 cm on centre and width.
constexpr double kTolerance = 0.03;

Doorways detect(const CloudXYZ& cloud, const DoorwayParams& params = {}) {
  const DetectionPoints input = collect_points(cloud, params.min_height_m, 4);
  return detect_doorways(input.points, input.fit_points, Eigen::Vector2d::Zero(), params);
}

Camera noisy_camera() {
  Camera camera;
  camera.range_sigma_m = 0.003;
  return camera;
}

// A 0.9 m opening centred at y = 0 in a wall 3 m ahead, a back wall 3 m further.
std::vector<SceneBox> single_doorway(double width = 0.9) {
  auto boxes = testing::wall_with_opening(3.0, -width / 2, width / 2);
  boxes.push_back({{6.5, 0, 1.3}, {0.06, 6, 1.3}});
  return boxes;
}

TEST(WallFit, FindsTheWallPlane) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.005);
  std::vector<Eigen::Vector3f> points;
  std::vector<int> all;
  for (double y = -2; y <= 2; y += 0.02)
    for (double z = 0.2; z <= 2.4; z += 0.05) {
      all.push_back(static_cast<int>(points.size()));
      points.emplace_back(2.0f + static_cast<float>(noise(rng)), static_cast<float>(y),
                          static_cast<float>(z));
    }
  for (int k = 0; k < 3000; ++k) {  // clutter: a third of the points
    all.push_back(static_cast<int>(points.size()));
    points.emplace_back(std::uniform_real_distribution<float>(0, 4)(rng),
                        std::uniform_real_distribution<float>(-2, 2)(rng), 1.0f);
  }
  std::vector<int> inliers;
  auto wall = fit_vertical_wall(points, all, 0.02, 200, 100, 1, inliers);
  ASSERT_TRUE(wall);
  face_towards(*wall, Eigen::Vector2d::Zero());
  EXPECT_NEAR(wall->normal.x(), -1.0, 1e-3);
  EXPECT_NEAR(wall->offset, 2.0, 0.003);
  EXPECT_GE(inliers.size(), 201u * 45u * 95u / 100u);  // 95% of the wall's points
}

TEST(Detector, FindsAnOpenDoorway) {
  const Doorways found = detect(testing::render(single_doorway(), noisy_camera()));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].center.x(), 3.0, kTolerance);
  EXPECT_NEAR(found[0].center.y(), 0.0, kTolerance);
  EXPECT_EQ(found[0].center.z(), 0.0);
  EXPECT_NEAR(found[0].width, 0.9, kTolerance);
  EXPECT_NEAR(found[0].normal.x(), -1.0, 1e-3);  // towards the sensor
  EXPECT_NEAR(found[0].normal.z(), 0.0, 1e-12);
  EXPECT_GT(found[0].score, 0.0);
}

TEST(Detector, OrganisedAndUnorganisedCloudsGiveTheSameDoorway) {
  const CloudXYZ organised = testing::render(single_doorway(), noisy_camera());
  const Doorways a = detect(organised);
  const Doorways b = detect(testing::unorganised(organised, 5));
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  // The walls are fitted on different subsamples (grid stride vs every 16th point), so the
  // planes differ by the fit's noise: 2 cm.
  EXPECT_NEAR((a[0].center - b[0].center).norm(), 0.0, 0.02);
  EXPECT_NEAR(a[0].width, b[0].width, 0.02);
}

TEST(Detector, ViewedAtAnAngle) {
  Camera camera = noisy_camera();  // 2.5 m from the doorway, 50 degrees off its normal
  const double offset = 50 * M_PI / 180;
  camera.position = {3.0 - 2.5 * std::cos(offset), -2.5 * std::sin(offset), 0.9};
  camera.yaw = offset;
  const DetectionPoints input = collect_points(testing::render(single_doorway(), camera), 0.1, 4);
  const Doorways from_camera =
      detect_doorways(input.points, input.fit_points, camera.position.head<2>(), DoorwayParams{});
  ASSERT_EQ(from_camera.size(), 1u);
  EXPECT_NEAR(from_camera[0].center.y(), 0.0, kTolerance);
  EXPECT_NEAR(from_camera[0].width, 0.9, kTolerance);
}

TEST(Detector, RejectsOpeningsOutsideTheWidthRange) {
  EXPECT_TRUE(detect(testing::render(single_doorway(0.7), noisy_camera())).empty());
  EXPECT_TRUE(detect(testing::render(single_doorway(1.9), noisy_camera())).empty());
  DoorwayParams narrow;  // the 0.81-1.22 m range of other sources
  narrow.min_width_m = 0.6;
  EXPECT_EQ(detect(testing::render(single_doorway(0.7), noisy_camera()), narrow).size(), 1u);
}

TEST(Detector, RejectsAnOpeningWithSomethingInIt) {
  auto boxes = single_doorway();
  boxes.push_back({{3.0, 0.1, 0.5}, {0.05, 0.2, 0.3}});  // a box standing in the opening
  EXPECT_TRUE(detect(testing::render(boxes, noisy_camera())).empty());
}

TEST(Detector, RejectsAClosedDoorSetBackFromTheWall) {
  auto boxes = single_doorway();
  boxes.push_back(
      testing::door_leaf(3.10, 0.45, 0.9, 0.0));  // front face 8 cm behind the wall face
  EXPECT_TRUE(detect(testing::render(boxes, noisy_camera())).empty());
  DoorwayParams paper_only;  // the paper's rectangle alone: the leaf is outside the wall band
  paper_only.clearance_depth_m = 0;
  EXPECT_EQ(detect(testing::render(boxes, noisy_camera()), paper_only).size(), 1u);
}

TEST(Detector, RejectsAPartlyOpenDoorButNotAFullyOpenOne) {
  auto ajar = single_doorway();
  ajar.push_back(testing::door_leaf(3.14, 0.45, 0.88, 30 * M_PI / 180));
  EXPECT_TRUE(detect(testing::render(ajar, noisy_camera())).empty());
  auto open = single_doorway();
  open.push_back(testing::door_leaf(3.14, 0.45, 0.88, 90 * M_PI / 180));
  const Doorways found = detect(testing::render(open, noisy_camera()));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].center.y(), 0.0, 0.05);  // the leaf against the jamb narrows it a little
}

TEST(Detector, RejectsAShadowGapInTheBackWall) {
  // No opening in the front; a free-standing panel 1.5 m ahead shades 1.2 m of the wall at 3 m.
  std::vector<SceneBox> boxes = {{{3.06, 0, 1.3}, {0.06, 6, 1.3}},
                                 {{1.5, 0, 1.3}, {0.02, 0.3, 1.3}}};
  EXPECT_TRUE(detect(testing::render(boxes, noisy_camera())).empty());
  DoorwayParams no_line_of_sight;
  no_line_of_sight.check_line_of_sight = false;
  EXPECT_FALSE(detect(testing::render(boxes, noisy_camera()), no_line_of_sight).empty());
}

TEST(Detector, TwoDoorwaysInOneWall) {
  auto boxes = testing::wall_with_opening(3.0, -1.5, -0.6);     // first opening
  boxes.erase(boxes.begin());                                   // drop the wall left of it
  boxes.push_back({{3.06, -0.15, 1.3}, {0.06, 0.45, 1.3}});     // wall between the openings
  boxes.push_back({{3.06, 2.6, 1.3}, {0.06, 1.4, 1.3}});        // wall left of the second
  boxes.push_back({{3.06, 0.75, 2.325}, {0.06, 0.45, 0.275}});  // head of the second
  boxes.push_back({{6.5, 0, 1.3}, {0.06, 6, 1.3}});
  const Doorways found = detect(testing::render(boxes, noisy_camera()));
  ASSERT_EQ(found.size(), 2u);
  std::vector<double> centres = {found[0].center.y(), found[1].center.y()};
  std::sort(centres.begin(), centres.end());
  EXPECT_NEAR(centres[0], -1.05, kTolerance);
  EXPECT_NEAR(centres[1], 0.75, kTolerance);
}

TEST(Detector, EmptyAndAllNaNCloudsGiveNoDoorways) {
  EXPECT_TRUE(detect(CloudXYZ()).empty());
  CloudXYZ nan_cloud(4, 3);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(detect(nan_cloud).empty());
}

TEST(PclBaseline, FindsTheSameDoorways) {
  auto boxes = single_doorway();
  boxes.push_back(testing::door_leaf(3.14, 0.45, 0.88, 90 * M_PI / 180));
  const CloudXYZ cloud = testing::render(boxes, noisy_camera());
  const Doorways fast = detect(cloud);
  const Doorways baseline =
      detect_doorways_pcl_baseline(cloud, Eigen::Vector2d::Zero(), DoorwayParams{});
  ASSERT_EQ(fast.size(), 1u);
  ASSERT_EQ(baseline.size(), 1u);
  // The baseline marches in 1 cm steps: gap ends agree within a step plus δ.
  EXPECT_NEAR((fast[0].center - baseline[0].center).norm(), 0.0, 0.02);
  EXPECT_NEAR(fast[0].width, baseline[0].width, 0.03);
  EXPECT_TRUE(
      detect_doorways_pcl_baseline(CloudXYZ(), Eigen::Vector2d::Zero(), DoorwayParams{}).empty());
}

}  // namespace
}  // namespace lintel::doorway
