// cloud.octree_downsample, cloud.outlier_removal, cloud.project_plane, cloud.hull and
// cloud.oriented_box on small hand-made clouds with known answers, plus NaN and empty
// inputs and a check that every new cloud node declares its example.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>
#include <random>

#include "graph/testing.hpp"
#include "node_test_utils.hpp"
#include "nodes/common/cloud_models.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;

using testing::kNaN;
using testing::share;

// n x n x n points on a 1 cm grid starting at `origin`.
CloudXYZ cube_grid(int n, Eigen::Vector3f origin = Eigen::Vector3f::Zero()) {
  CloudXYZ cloud;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        cloud.push_back(pcl::PointXYZ(origin.x() + 0.01f * static_cast<float>(i) + 0.005f,
                                      origin.y() + 0.01f * static_cast<float>(j) + 0.005f,
                                      origin.z() + 0.01f * static_cast<float>(k) + 0.005f));
  return cloud;
}

// --- octree downsample ------------------------------------------------------------------------

TEST(CloudOctreeDownsample, MatchesTheVoxelGridOnAlignedData) {
  // 20^3 points, 1 cm apart, in [0, 0.2)^3: a 4 cm leaf holds 4^3 points, 5^3 leaves.
  const auto cloud = share(cube_grid(20));
  NodeHarness octree(node_registry(), "cloud.octree_downsample", "{resolution_m: 0.04}");
  octree.feed("cloud", cloud);
  octree.run();
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample", "{leaf_m: 0.04}");
  voxel.feed("cloud", cloud);
  voxel.run();
  // The octree's cube starts at the bounding-box corner (0.005), the voxel grid at 0; on
  // this grid both split the points into the same 4 x 4 x 4 blocks.
  EXPECT_EQ(octree.output<CloudXYZ>("cloud")->size(), 125u);
  EXPECT_EQ(voxel.output<CloudXYZ>("cloud")->size(), 125u);
}

TEST(CloudOctreeDownsample, NearestModeKeepsMeasuredPointsAndColours) {
  CloudXYZRGB cloud;
  for (const auto& p : cube_grid(8)) {
    pcl::PointXYZRGB q(static_cast<std::uint8_t>(p.x * 1000), 10, 20);
    q.x = p.x, q.y = p.y, q.z = p.z;
    cloud.push_back(q);
  }
  cloud.push_back(pcl::PointXYZRGB());
  cloud.back().x = kNaN;
  cloud.is_dense = false;
  NodeHarness octree(node_registry(), "cloud.octree_downsample",
                     "{resolution_m: 0.04, mode: nearest}");
  octree.feed("cloud", share(cloud));
  octree.run();
  const auto out = octree.output<CloudXYZRGB>("cloud");
  ASSERT_EQ(out->size(), 8u);  // 8 cm cube / 4 cm leaves
  for (const auto& p : *out) {
    bool found = false;
    for (const auto& q : cloud) found |= q.x == p.x && q.y == p.y && q.z == p.z && q.r == p.r;
    EXPECT_TRUE(found) << "nearest mode must return an input point";
  }

  NodeHarness empty(node_registry(), "cloud.octree_downsample");
  empty.feed("cloud", share(CloudXYZ(3, 1, pcl::PointXYZ(kNaN, kNaN, kNaN))));
  empty.run();
  EXPECT_TRUE(empty.output<CloudXYZ>("cloud")->empty());
}

// --- outlier removal ---------------------------------------------------------------------------

TEST(CloudOutlierRemoval, StatisticalAndRadiusDropIsolatedPoints) {
  CloudXYZ cloud = cube_grid(10);                                // 1000 points, 1 cm apart
  cloud.insert(cloud.begin(), pcl::PointXYZ(kNaN, kNaN, kNaN));  // indices must map back
  cloud.push_back(pcl::PointXYZ(1, 1, 1));
  cloud.push_back(pcl::PointXYZ(-1, 0.5f, 0));
  cloud.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  cloud.is_dense = false;
  for (const char* params : {"{method: statistical, mean_k: 8, stddev_mul: 3.0}",
                             "{method: radius, radius_m: 0.015, min_neighbors: 2}"}) {
    NodeHarness filter(node_registry(), "cloud.outlier_removal", params);
    filter.feed("cloud", share(cloud));
    filter.run();
    const auto out = filter.output<CloudXYZ>("cloud");
    // Grid points are 1 cm from 3-6 neighbours; the two far points are 1 m from anything.
    EXPECT_EQ(out->size(), 1000u) << params;
    for (const auto& p : *out) EXPECT_TRUE(std::isfinite(p.x) && p.x < 0.2f) << params;
  }
  NodeHarness filter(node_registry(), "cloud.outlier_removal");
  CloudXYZ single;
  single.push_back(pcl::PointXYZ(0, 0, 0));
  filter.feed("cloud", share(single));
  filter.run();
  EXPECT_TRUE(filter.output<CloudXYZ>("cloud")->empty());
}

// --- projection --------------------------------------------------------------------------------

TEST(CloudProjectPlane, ProjectsOntoParameterOrFittedPlane) {
  CloudXYZI cloud;
  pcl::PointXYZI p;
  p.x = 1, p.y = 2, p.z = 3, p.intensity = 9;
  cloud.push_back(p);
  p.x = kNaN;
  cloud.push_back(p);
  NodeHarness project(node_registry(), "cloud.project_plane",
                      "{coefficients: [0, 0, 2, -2]}");  // z = 1
  project.feed("cloud", share(cloud));
  project.run();
  auto out = project.output<CloudXYZI>("cloud");
  ASSERT_EQ(out->size(), 1u);
  EXPECT_NEAR((*out)[0].z, 1.0f, 1e-6f);
  EXPECT_NEAR((*out)[0].x, 1.0f, 1e-6f);
  EXPECT_EQ((*out)[0].intensity, 9.0f);

  Planes planes(1);
  planes[0].coefficients = Eigen::Vector4d(1, 1, 0, 0).normalized();  // x + y = 0
  project.feed("planes", std::make_shared<const Planes>(planes));
  project.run();
  out = project.output<CloudXYZI>("cloud");
  EXPECT_NEAR((*out)[0].x, -0.5f, 1e-6f);  // (1, 2) - 1.5 (1, 1)
  EXPECT_NEAR((*out)[0].y, 0.5f, 1e-6f);
  EXPECT_NEAR((*out)[0].z, 3.0f, 1e-6f);

  project.feed("planes", std::make_shared<const Planes>());  // no plane found upstream
  project.run();
  EXPECT_TRUE(project.output<CloudXYZI>("cloud")->empty());
}

// --- hull --------------------------------------------------------------------------------------

CloudXYZ filled_square(float side, int n, float z) {
  CloudXYZ cloud;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      cloud.push_back(pcl::PointXYZ(side * static_cast<float>(i) / static_cast<float>(n),
                                    side * static_cast<float>(j) / static_cast<float>(n), z));
  return cloud;
}

TEST(CloudHull, ConvexHullOfASquare) {
  NodeHarness hull(node_registry(), "cloud.hull");
  hull.feed("cloud", share(filled_square(1.0f, 10, 0.5f)));
  hull.run();
  const auto polygon = hull.output<Polygon>("polygon");
  EXPECT_NEAR(polygon->area_m2, 1.0, 1e-5);
  // qhull keeps only the corners (collinear boundary points are not vertices).
  ASSERT_EQ(polygon->vertices.size(), 4u);
  for (const auto& v : polygon->vertices) {
    EXPECT_NEAR(v.z(), 0.5, 1e-5);
    EXPECT_TRUE(std::abs(v.x()) < 1e-5 || std::abs(v.x() - 1) < 1e-5);
    EXPECT_TRUE(std::abs(v.y()) < 1e-5 || std::abs(v.y() - 1) < 1e-5);
  }
}

TEST(CloudHull, ConcaveHullFollowsAnLShape) {
  // A 1 m x 1 m square on a 5 cm grid without its upper-right 0.5 m x 0.5 m quarter: 0.75 m^2.
  CloudXYZ cloud;
  for (const auto& p : filled_square(1.0f, 20, 0.0f))
    if (!(p.x > 0.52f && p.y > 0.52f)) cloud.push_back(p);
  NodeHarness concave(node_registry(), "cloud.hull", "{type: concave, alpha_m: 0.1}");
  concave.feed("cloud", share(cloud));
  concave.run();
  NodeHarness convex(node_registry(), "cloud.hull");
  convex.feed("cloud", share(cloud));
  convex.run();
  // The boundary of the sampled L runs through the outermost samples (at 0.5 m on the inner
  // edges): area 0.75 m^2; the convex hull also covers the missing corner triangle (0.875).
  EXPECT_NEAR(concave.output<Polygon>("polygon")->area_m2, 0.75, 0.01);
  EXPECT_NEAR(convex.output<Polygon>("polygon")->area_m2, 0.875, 1e-5);
}

TEST(CloudHull, DegenerateInputsGiveAnEmptyPolygon) {
  NodeHarness hull(node_registry(), "cloud.hull");
  CloudXYZ collinear;
  for (int i = 0; i < 10; ++i) collinear.push_back(pcl::PointXYZ(static_cast<float>(i), 0, 0));
  CloudXYZ nan_cloud(5, 1, pcl::PointXYZ(kNaN, kNaN, kNaN));
  for (const CloudXYZ& cloud : {CloudXYZ(), nan_cloud, collinear}) {
    hull.feed("cloud", share(cloud));
    hull.run();
    EXPECT_TRUE(hull.output<Polygon>("polygon")->vertices.empty());
    EXPECT_EQ(hull.output<Polygon>("polygon")->area_m2, 0.0);
  }
}

// --- oriented box ------------------------------------------------------------------------------

TEST(CloudOrientedBox, RecoversARotatedBox) {
  // Uniform points in a 1.0 x 0.4 x 0.1 m box, rotated by (10, -20, 35) deg and moved.
  const Eigen::Isometry3d T = pose_from_xyz_rpy_deg({2, -1, 0.5, 10, -20, 35});
  const Eigen::Vector3d half(0.5, 0.2, 0.05);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> unit(-1, 1);
  CloudXYZ cloud;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d local(unit(rng) * half.x(), unit(rng) * half.y(), unit(rng) * half.z());
    cloud.push_back(pcl::PointXYZ(0, 0, 0));
    cloud.back().getVector3fMap() = (T * local).cast<float>();
  }
  for (const Eigen::Vector3d& corner : {half, Eigen::Vector3d(-half)}) {  // extremes present
    cloud.push_back(pcl::PointXYZ(0, 0, 0));
    cloud.back().getVector3fMap() = (T * corner).cast<float>();
  }
  NodeHarness obb(node_registry(), "cloud.oriented_box");
  obb.feed("cloud", share(cloud));
  obb.run();
  const auto boxes = obb.output<OrientedBoxes>("boxes");
  ASSERT_EQ(boxes->size(), 1u);
  const OrientedBox& box = (*boxes)[0];
  // PCA axes of 5000 uniform points: the sample covariance's eigenvectors are off by about
  // 1/sqrt(N) relative to the gaps between eigenvalues, well under 1 deg here, so the
  // extents along them are within ~1 cm of the true 1.0, 0.4, 0.1 m.
  EXPECT_NEAR(box.extents.x(), 1.0, 0.01);
  EXPECT_NEAR(box.extents.y(), 0.4, 0.01);
  EXPECT_NEAR(box.extents.z(), 0.1, 0.01);
  EXPECT_LT((box.center - T.translation()).norm(), 0.01);
  EXPECT_GT(std::abs(box.rotation.col(0).dot(T.linear().col(0))), std::cos(1 * M_PI / 180));
  EXPECT_NEAR(box.rotation.determinant(), 1.0, 1e-9);
  EXPECT_EQ(box.point_count, 5002);
}

TEST(CloudOrientedBox, UprightBoxesPerCluster) {
  CloudXYZ cloud = cube_grid(5);  // 4 cm cube
  for (const auto& p : cube_grid(5, Eigen::Vector3f(1, 0, 0))) cloud.push_back(p);
  cloud.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  Clusters clusters;
  clusters.indices.resize(3);
  for (int i = 0; i < 125; ++i) clusters.indices[0].push_back(i);
  for (int i = 125; i < 250; ++i) clusters.indices[1].push_back(i);
  clusters.indices[2] = {250};  // only a NaN point: no box
  NodeHarness obb(node_registry(), "cloud.oriented_box", "{upright: true}");
  obb.feed("cloud", share(cloud)).feed("clusters", std::make_shared<const Clusters>(clusters));
  obb.run();
  const auto boxes = obb.output<OrientedBoxes>("boxes");
  ASSERT_EQ(boxes->size(), 2u);
  EXPECT_NEAR((*boxes)[1].center.x(), 1.025, 1e-5);
  EXPECT_NEAR((*boxes)[1].extents.z(), 0.04, 1e-5);
  EXPECT_EQ((*boxes)[0].rotation.col(2), Eigen::Vector3d::UnitZ());

  obb.feed("cloud", share(CloudXYZ()));
  EXPECT_THROW(obb.run(), graph::NodeError);  // cluster indices outside the cloud
}

TEST(CloudNodes, NewNodesDeclareExamplesThatNameThem) {
  for (const char* type :
       {"cloud.octree_downsample", "cloud.normals", "cloud.normal_filter",
        "cloud.euclidean_clusters", "cloud.fit_plane", "cloud.fit_line", "cloud.outlier_removal",
        "cloud.project_plane", "cloud.hull", "cloud.oriented_box"}) {
    const graph::NodeSpec* spec = node_registry().find(type);
    ASSERT_NE(spec, nullptr) << type;
    EXPECT_NE(spec->example.find(std::string("type: ") + type), std::string::npos) << type;
  }
}

}  // namespace
}  // namespace lintel
