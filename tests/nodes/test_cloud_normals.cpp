// cloud.normals (radius, knn, integral image, with and without a sensor pose),
// cloud.normal_filter on the faces of a box, and cloud.euclidean_clusters with and without
// the normal-angle condition, on small hand-made clouds with known answers.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "graph/testing.hpp"
#include "node_test_utils.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;

using testing::kNaN;
using testing::share;

// Grid of step 1 cm on the plane z = height, x, y in [0, size).
CloudXYZ flat_grid(float height, int size = 30) {
  CloudXYZ cloud;
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j)
      cloud.push_back(
          pcl::PointXYZ(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), height));
  return cloud;
}

// The surface of the axis-aligned box [0, 0.4] x [0, 0.4] x [0, 0.4] sampled every 2 cm,
// each face inset by half a step so edge points belong to one face only.
CloudXYZ box_surface() {
  CloudXYZ cloud;
  const int n = 20;
  auto at = [](int k) { return 0.01f + 0.02f * static_cast<float>(k); };
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      cloud.push_back(pcl::PointXYZ(at(a), at(b), 0.0f));
      cloud.push_back(pcl::PointXYZ(at(a), at(b), 0.4f));
      cloud.push_back(pcl::PointXYZ(0.0f, at(a), at(b)));
      cloud.push_back(pcl::PointXYZ(0.4f, at(a), at(b)));
      cloud.push_back(pcl::PointXYZ(at(a), 0.0f, at(b)));
      cloud.push_back(pcl::PointXYZ(at(a), 0.4f, at(b)));
    }
  return cloud;
}

TEST(CloudNormals, RadiusAndKnnFindThePlaneNormalFacingTheViewpoint) {
  for (const char* params : {"{method: radius, radius_m: 0.03, viewpoint: [0, 0, 5]}",
                             "{method: knn, k: 12, viewpoint: [0, 0, 5]}"}) {
    NodeHarness normals(node_registry(), "cloud.normals", params);
    normals.feed("cloud", share(flat_grid(1.0f)));
    normals.run();
    const auto out = normals.output<CloudXYZINormal>("cloud");
    ASSERT_EQ(out->size(), 900u) << params;
    for (const auto& p : *out) {
      // Exact grid: PCA of coplanar points gives the normal to float precision.
      ASSERT_NEAR(p.normal_z, 1.0f, 1e-5f) << params;
      ASSERT_NEAR(p.curvature, 0.0f, 1e-5f) << params;
      ASSERT_EQ(p.intensity, 0.0f);
    }
  }
  NodeHarness below(node_registry(), "cloud.normals", "{radius_m: 0.03, viewpoint: [0, 0, -5]}");
  below.feed("cloud", share(flat_grid(1.0f)));
  below.run();
  EXPECT_NEAR((*below.output<CloudXYZINormal>("cloud"))[0].normal_z, -1.0f, 1e-5f);
}

TEST(CloudNormals, SensorPoseGivesTheViewpointAndNaNPointsStayNaN) {
  CloudXYZI cloud;
  for (const auto& p : flat_grid(1.0f)) {
    pcl::PointXYZI q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.intensity = 3;
    cloud.push_back(q);
  }
  cloud[10].x = kNaN;
  pcl::PointXYZI lonely;  // no neighbour within the radius: no normal
  lonely.x = 5, lonely.y = 5, lonely.z = 5, lonely.intensity = 1;
  cloud.push_back(lonely);
  cloud.is_dense = false;
  NodeHarness normals(node_registry(), "cloud.normals", "{radius_m: 0.03}");
  normals.feed("cloud", share(cloud))
      .feed("sensor_pose",
            std::make_shared<const Pose>(Pose{pose_from_xyz_rpy_deg({0, 0, -2, 0, 0, 0})}));
  normals.run();
  const auto out = normals.output<CloudXYZINormal>("cloud");
  ASSERT_EQ(out->size(), cloud.size());
  EXPECT_NEAR((*out)[0].normal_z, -1.0f, 1e-5f);  // faces the sensor below
  EXPECT_EQ((*out)[0].intensity, 3.0f);
  EXPECT_TRUE(std::isnan((*out)[10].normal_x));
  EXPECT_TRUE(std::isnan(out->back().normal_x));
  EXPECT_EQ(out->back().intensity, 1.0f);

  normals.feed("cloud", share(CloudXYZI()));
  normals.run();
  EXPECT_TRUE(normals.output<CloudXYZINormal>("cloud")->empty());
}

// An organised 40 x 30 "depth image" of a wall 2 m ahead of a sensor (optical frame: z forward).
CloudXYZ organised_wall() {
  CloudXYZ cloud(40, 30);
  for (std::uint32_t r = 0; r < 30; ++r)
    for (std::uint32_t c = 0; c < 40; ++c)
      cloud.at(c, r) = pcl::PointXYZ((static_cast<float>(c) - 20) * 0.01f,
                                     (static_cast<float>(r) - 15) * 0.01f, 2.0f);
  return cloud;
}

TEST(CloudNormals, IntegralImageOnAnOrganisedWall) {
  NodeHarness normals(node_registry(), "cloud.normals",
                      "{method: integral_image, smoothing_size_px: 5}");
  normals.feed("cloud", share(organised_wall()));
  normals.run();
  const auto out = normals.output<CloudXYZINormal>("cloud");
  ASSERT_EQ(out->width, 40u);
  ASSERT_EQ(out->height, 30u);
  const auto& centre = out->at(20, 15);
  EXPECT_NEAR(centre.normal_z, -1.0f, 1e-3f);  // faces the sensor at the origin

  // The same wall in the base frame of a camera at 1 m height looking along x
  // (optical z -> base x, optical x -> base -y, optical y -> base -z).
  const Eigen::Isometry3d T_base_sensor = pose_from_xyz_rpy_deg({0, 0, 1, -90, 0, -90});
  CloudXYZ base = organised_wall();
  for (auto& p : base)
    p.getVector3fMap() = (T_base_sensor * p.getVector3fMap().cast<double>()).cast<float>();
  NodeHarness posed(node_registry(), "cloud.normals",
                    "{method: integral_image, smoothing_size_px: 5}");
  posed.feed("cloud", share(base))
      .feed("sensor_pose", std::make_shared<const Pose>(Pose{T_base_sensor}));
  posed.run();
  const auto& p = posed.output<CloudXYZINormal>("cloud")->at(20, 15);
  EXPECT_NEAR(p.x, 2.0f, 1e-5f);
  EXPECT_NEAR(p.normal_x, -1.0f, 1e-3f);  // wall normal towards the robot, in the base frame

  CloudXYZ flat = organised_wall();
  flat.width = 1200;
  flat.height = 1;
  normals.feed("cloud", share(flat));
  EXPECT_THROW(normals.run(), graph::NodeError);
}

TEST(CloudNormalFilter, KeepsTheSidesOrTheTopAndBottomOfABox) {
  NodeHarness normals(node_registry(), "cloud.normals",
                      "{radius_m: 0.03, viewpoint: [0.2, 0.2, 0.2]}");
  normals.feed("cloud", share(box_surface()));
  normals.run();
  const auto with_normals = normals.output<CloudXYZINormal>("cloud");
  ASSERT_EQ(with_normals->size(), 2400u);

  NodeHarness sides(node_registry(), "cloud.normal_filter", "{axis: [0, 0, 1], max_angle_deg: 10}");
  sides.feed("cloud", with_normals);
  sides.run();
  const auto side_points = sides.output<CloudXYZINormal>("cloud");
  NodeHarness caps(node_registry(), "cloud.normal_filter",
                   "{axis: [0, 0, 1], mode: parallel, max_angle_deg: 10}");
  caps.feed("cloud", with_normals);
  caps.run();
  const auto cap_points = caps.output<CloudXYZINormal>("cloud");
  // Points within 3 cm of an edge see two faces and get tilted normals; the face interiors
  // (16 x 16 of 20 x 20 samples per face) are flat. Sides: 4 faces, caps: 2.
  EXPECT_GE(side_points->size(), 4u * 256u);
  EXPECT_LE(side_points->size(), 4u * 400u);
  EXPECT_GE(cap_points->size(), 2u * 256u);
  EXPECT_LE(cap_points->size(), 2u * 400u);
  for (const auto& p : *side_points)
    EXPECT_LT(std::abs(p.normal_z), std::sin(10 * M_PI / 180) + 1e-6);
  for (const auto& p : *cap_points) {
    EXPECT_GT(std::abs(p.normal_z), std::cos(10 * M_PI / 180) - 1e-6);
    EXPECT_TRUE(std::abs(p.z) < 1e-6f || std::abs(p.z - 0.4f) < 1e-6f);
  }

  CloudXYZINormal nan_normals(3, 1);
  for (auto& p : nan_normals) p.x = p.y = p.z = 0, p.normal_x = p.normal_y = p.normal_z = kNaN;
  sides.feed("cloud", share(nan_normals));
  sides.run();
  EXPECT_TRUE(sides.output<CloudXYZINormal>("cloud")->empty());
}

// --- clusters --------------------------------------------------------------------------------

TEST(CloudEuclideanClusters, SplitsTwoGroupsFartherApartThanTheTolerance) {
  CloudXYZ cloud = flat_grid(0.0f, 10);  // 100 points
  // A NaN point first: the k-d tree is built on the finite points only, so its results must
  // map back to cloud indices.
  cloud.insert(cloud.begin(), pcl::PointXYZ(kNaN, kNaN, kNaN));
  for (const auto& p : flat_grid(0.0f, 8))
    cloud.push_back(pcl::PointXYZ(p.x + 0.2f, p.y, p.z));  // 64, gap 11 cm
  cloud.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  cloud.push_back(pcl::PointXYZ(3, 3, 3));  // alone: below min_points
  cloud.is_dense = false;
  NodeHarness clusters(node_registry(), "cloud.euclidean_clusters",
                       "{tolerance_m: 0.05, min_points: 5}");
  clusters.feed("cloud", share(cloud));
  clusters.run();
  const auto groups = clusters.output<Clusters>("clusters");
  ASSERT_EQ(groups->indices.size(), 2u);
  EXPECT_EQ(groups->indices[0].size(), 100u);  // largest first
  EXPECT_EQ(groups->indices[1].size(), 64u);
  const auto out = clusters.output<CloudXYZ>("cloud");
  ASSERT_EQ(out->size(), 164u);
  for (const auto& p : *out) EXPECT_TRUE(std::isfinite(p.x));
  for (int i : groups->indices[0]) EXPECT_LT((*out)[static_cast<std::size_t>(i)].x, 0.1f);
  for (int i : groups->indices[1]) EXPECT_GE((*out)[static_cast<std::size_t>(i)].x, 0.2f);

  NodeHarness one(node_registry(), "cloud.euclidean_clusters",
                  "{tolerance_m: 0.15, min_points: 5}");
  one.feed("cloud", share(cloud));
  one.run();
  EXPECT_EQ(one.output<Clusters>("clusters")->indices.size(), 1u);

  one.feed("cloud", share(CloudXYZ(4, 1, pcl::PointXYZ(kNaN, kNaN, kNaN))));
  one.run();
  EXPECT_TRUE(one.output<Clusters>("clusters")->indices.empty());
  EXPECT_TRUE(one.output<CloudXYZ>("cloud")->empty());
}

TEST(CloudEuclideanClusters, NormalAngleSplitsACrease) {
  // An L: a floor strip (normal +z) meeting a wall strip (normal -x) along x = 0.3, with
  // exact normals, all points 1 cm apart so distance alone joins them.
  CloudXYZINormal cloud;
  auto add = [&](float x, float y, float z, float nx, float nz) {
    pcl::PointXYZINormal p;
    p.x = x, p.y = y, p.z = z, p.intensity = 0;
    p.normal_x = nx, p.normal_y = 0, p.normal_z = nz, p.curvature = 0;
    cloud.push_back(p);
  };
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 10; ++j)
      add(0.01f * static_cast<float>(i), 0.01f * static_cast<float>(j), 0, 0, 1);
  for (int k = 1; k <= 20; ++k)
    for (int j = 0; j < 10; ++j)
      add(0.3f, 0.01f * static_cast<float>(j), 0.01f * static_cast<float>(k), -1, 0);
  NodeHarness plain(node_registry(), "cloud.euclidean_clusters", "{tolerance_m: 0.015}");
  plain.feed("cloud", share(cloud));
  plain.run();
  EXPECT_EQ(plain.output<Clusters>("clusters")->indices.size(), 1u);

  NodeHarness smooth(node_registry(), "cloud.euclidean_clusters",
                     "{tolerance_m: 0.015, max_normal_angle_deg: 20}");
  smooth.feed("cloud", share(cloud));
  smooth.run();
  const auto groups = smooth.output<Clusters>("clusters");
  ASSERT_EQ(groups->indices.size(), 2u);
  EXPECT_EQ(groups->indices[0].size(), 300u);
  EXPECT_EQ(groups->indices[1].size(), 200u);
  const auto out = smooth.output<CloudXYZINormal>("cloud");
  for (int i : groups->indices[1]) EXPECT_EQ((*out)[static_cast<std::size_t>(i)].normal_x, -1.0f);

  smooth.feed("cloud", share(flat_grid(0.0f)));  // no normals
  EXPECT_THROW(smooth.run(), graph::NodeError);
}

}  // namespace
}  // namespace lintel

namespace lintel {
namespace {

// CloudXYZINormal is in the Cloud family: crop, transform, voxel grid and octree take it and
// keep the normals meaningful (rotated with the points, renormalised after averaging).
TEST(CloudNormals, FrontEndNodesKeepNormalsMeaningful) {
  CloudXYZINormal cloud(2, 1);
  for (auto& p : cloud) {
    p.x = p.y = p.z = 0.5f;
    p.normal_x = 1.0f;
    p.normal_y = p.normal_z = 0.0f;
  }
  cloud[1].normal_x = 0.0f;  // the two normals of one voxel disagree by 90 deg
  cloud[1].normal_y = 1.0f;
  const auto shared = std::make_shared<const CloudXYZINormal>(cloud);

  NodeHarness crop(node_registry(), "cloud.crop_box", "{min: [0, 0, 0], max: [1, 1, 1]}");
  crop.feed("cloud", shared).run();
  EXPECT_EQ(crop.output<CloudXYZINormal>("cloud")->size(), 2u);

  // A quarter turn about z maps normal x to y and the point (0.5, 0.5, 0.5) to (-0.5, 0.5, 0.5).
  Pose quarter_turn;
  quarter_turn.T = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  NodeHarness transform(node_registry(), "cloud.transform");
  transform.feed("cloud", shared).feed("transform", std::make_shared<const Pose>(quarter_turn));
  transform.run();
  const auto& turned = (*transform.output<CloudXYZINormal>("cloud"))[0];
  EXPECT_NEAR(turned.x, -0.5f, 1e-6f);
  EXPECT_NEAR(turned.normal_x, 0.0f, 1e-6f);
  EXPECT_NEAR(turned.normal_y, 1.0f, 1e-6f);

  NodeHarness voxel(node_registry(), "cloud.voxel_downsample", "{leaf_m: 1.0}");
  voxel.feed("cloud", shared).run();
  const auto& mean = (*voxel.output<CloudXYZINormal>("cloud"))[0];
  EXPECT_NEAR(mean.getNormalVector3fMap().norm(), 1.0f, 1e-5f);
  EXPECT_NEAR(mean.normal_x, std::sqrt(0.5f), 1e-5f);

  NodeHarness octree(node_registry(), "cloud.octree_downsample", "{resolution_m: 1.0}");
  octree.feed("cloud", shared).run();
  EXPECT_EQ(octree.output<CloudXYZINormal>("cloud")->size(), 1u);
}

}  // namespace
}  // namespace lintel
