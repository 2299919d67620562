// cloud.crop_box, cloud.voxel_downsample and cloud.transform on small clouds with known
// answers, including NaN, empty and organised inputs and the voxel overflow case.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graph/diagnostics.hpp"
#include "graph/testing.hpp"
#include "node_test_utils.hpp"

namespace lintel {
namespace {

using graph::NodeHarness;
using testing::node_registry;

using testing::kNaN;
using testing::share;

CloudXYZ line_of_points(int count, float step) {  // (0,0,0), (step,0,0), ...
  CloudXYZ cloud;
  for (int i = 0; i < count; ++i)
    cloud.push_back(pcl::PointXYZ(static_cast<float>(i) * step, 0, 0));
  return cloud;
}

std::vector<float> xs(const CloudXYZ& cloud) {
  std::vector<float> out;
  for (const auto& p : cloud) out.push_back(p.x);
  return out;
}

// --- crop box --------------------------------------------------------------------------------

TEST(CropBox, KeepsPointsInsideTheClosedBox) {
  NodeHarness crop(node_registry(), "cloud.crop_box", "{min: [1, -1, -1], max: [3, 1, 1]}");
  crop.feed("cloud", share(line_of_points(6, 1.0f)));  // x = 0..5
  crop.run();
  const auto out = crop.output<CloudXYZ>("cloud");
  EXPECT_EQ(xs(*out), (std::vector<float>{1, 2, 3}));  // bounds are inclusive
  EXPECT_EQ(out->height, 1u);
  EXPECT_EQ(out->width, 3u);
}

TEST(CropBox, NegativeKeepsPointsOutside) {
  NodeHarness crop(node_registry(), "cloud.crop_box",
                   "{min: [1, -1, -1], max: [3, 1, 1], negative: true}");
  crop.feed("cloud", share(line_of_points(6, 1.0f)));
  crop.run();
  EXPECT_EQ(xs(*crop.output<CloudXYZ>("cloud")), (std::vector<float>{0, 4, 5}));
}

TEST(CropBox, KeepsPointTypeAndFields) {
  CloudXYZI cloud;
  pcl::PointXYZI inside;
  inside.x = inside.y = inside.z = 0.5f;
  inside.intensity = 42;
  pcl::PointXYZI outside = inside;
  outside.x = 9;
  cloud.push_back(inside);
  cloud.push_back(outside);
  NodeHarness crop(node_registry(), "cloud.crop_box", "{min: [0, 0, 0], max: [1, 1, 1]}");
  crop.feed("cloud", share(cloud));
  crop.run();
  const auto out = crop.output<CloudXYZI>("cloud");
  ASSERT_EQ(out->size(), 1u);
  EXPECT_EQ((*out)[0].intensity, 42.0f);
}

TEST(CropBox, OrganisedCloudKeepsItsShapeWhenAsked) {
  CloudXYZ cloud(3, 2);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud[i] = pcl::PointXYZ(static_cast<float>(i), 0, 0);
  cloud[4] = pcl::PointXYZ(kNaN, kNaN, kNaN);
  cloud.is_dense = false;
  const auto input = share(cloud);

  NodeHarness organised(node_registry(), "cloud.crop_box",
                        "{min: [1, -1, -1], max: [3, 1, 1], keep_organized: true}");
  organised.feed("cloud", input);
  organised.run();
  const auto out = organised.output<CloudXYZ>("cloud");
  ASSERT_EQ(out->width, 3u);
  ASSERT_EQ(out->height, 2u);
  EXPECT_FALSE(out->is_dense);
  // Points 1..3 stay where they were; 0, 4 (NaN) and 5 become NaN.
  for (std::size_t i = 0; i < out->size(); ++i) {
    if (i >= 1 && i <= 3)
      EXPECT_EQ((*out)[i].x, static_cast<float>(i));
    else
      EXPECT_TRUE(std::isnan((*out)[i].x)) << i;
  }

  NodeHarness flat(node_registry(), "cloud.crop_box", "{min: [1, -1, -1], max: [3, 1, 1]}");
  flat.feed("cloud", input);
  flat.run();
  const auto flat_out = flat.output<CloudXYZ>("cloud");
  EXPECT_EQ(flat_out->height, 1u);
  EXPECT_TRUE(flat_out->is_dense);
  EXPECT_EQ(xs(*flat_out), (std::vector<float>{1, 2, 3}));
}

TEST(CropBox, NaNAndEmptyInputsGiveEmptyOutputs) {
  NodeHarness crop(node_registry(), "cloud.crop_box",
                   "{min: [-10, -10, -10], max: [10, 10, 10], negative: true}");
  CloudXYZ nan_cloud;
  nan_cloud.push_back(pcl::PointXYZ(kNaN, kNaN, kNaN));
  nan_cloud.is_dense = false;
  crop.feed("cloud", share(nan_cloud));  // NaN is neither inside nor outside: dropped
  crop.run();
  EXPECT_TRUE(crop.output<CloudXYZ>("cloud")->empty());
  crop.feed("cloud", share(CloudXYZ()));
  crop.run();
  EXPECT_TRUE(crop.output<CloudXYZ>("cloud")->empty());
}

TEST(CropBox, RejectsMinAboveMax) {
  try {
    NodeHarness crop(node_registry(), "cloud.crop_box", "{min: [0, 2, 0], max: [1, 1, 1]}");
    FAIL() << "accepted min.y > max.y";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("on y min = 2"), std::string::npos) << e.what();
  }
}

// --- voxel downsample ------------------------------------------------------------------------

// Two points per 1 m voxel of a 3 x 3 x 3 grid, at +0.25 and +0.75 on every axis: each
// voxel's centroid is its centre (i + 0.5, j + 0.5, k + 0.5).
CloudXYZI voxel_grid_points() {
  CloudXYZI cloud;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (float offset : {0.25f, 0.75f}) {
          pcl::PointXYZI p;
          p.x = static_cast<float>(i) + offset;
          p.y = static_cast<float>(j) + offset;
          p.z = static_cast<float>(k) + offset;
          p.intensity = offset * 4;  // 1 and 3: mean 2
          cloud.push_back(p);
        }
  return cloud;
}

TEST(VoxelDownsample, OneCentroidPerVoxel) {
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample", "{leaf_m: 1.0}");
  voxel.feed("cloud", share(voxel_grid_points()));
  voxel.run();
  const auto out = voxel.output<CloudXYZI>("cloud");
  ASSERT_EQ(out->size(), 27u);
  std::vector<std::array<float, 3>> centres;
  for (const auto& p : *out) {
    centres.push_back({p.x, p.y, p.z});
    EXPECT_NEAR(p.intensity, 2.0f, 1e-6f);
  }
  std::sort(centres.begin(), centres.end());
  std::size_t n = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k, ++n) {
        // Mean of two floats that are exact in binary: exact up to float rounding (1e-6).
        EXPECT_NEAR(centres[n][0], i + 0.5f, 1e-6f);
        EXPECT_NEAR(centres[n][1], j + 0.5f, 1e-6f);
        EXPECT_NEAR(centres[n][2], k + 0.5f, 1e-6f);
      }
}

TEST(VoxelDownsample, SkipsNaNPoints) {
  CloudXYZI cloud = voxel_grid_points();
  pcl::PointXYZI nan_point;
  nan_point.x = nan_point.y = nan_point.z = kNaN;
  cloud.insert(cloud.begin() + 5, nan_point);
  cloud.push_back(nan_point);
  cloud.is_dense = false;
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample", "{leaf_m: 1.0}");
  voxel.feed("cloud", share(cloud));
  voxel.run();
  const auto out = voxel.output<CloudXYZI>("cloud");
  EXPECT_EQ(out->size(), 27u);
  for (const auto& p : *out) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.intensity));
}

TEST(VoxelDownsample, DropsSparseVoxels) {
  CloudXYZ cloud;
  cloud.push_back(pcl::PointXYZ(0.1f, 0.1f, 0.1f));
  cloud.push_back(pcl::PointXYZ(0.2f, 0.2f, 0.2f));
  cloud.push_back(pcl::PointXYZ(5.5f, 5.5f, 5.5f));  // alone in its voxel
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample",
                    "{leaf_m: 1.0, min_points_per_voxel: 2}");
  voxel.feed("cloud", share(cloud));
  voxel.run();
  const auto out = voxel.output<CloudXYZ>("cloud");
  ASSERT_EQ(out->size(), 1u);
  EXPECT_NEAR((*out)[0].x, 0.15f, 1e-6f);
}

TEST(VoxelDownsample, EmptyAndAllNaNInputsGiveEmptyOutputs) {
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample");
  voxel.feed("cloud", share(CloudXYZ()));
  voxel.run();
  EXPECT_TRUE(voxel.output<CloudXYZ>("cloud")->empty());
  CloudXYZ nan_cloud(4, 1, pcl::PointXYZ(kNaN, kNaN, kNaN));
  nan_cloud.is_dense = false;
  voxel.feed("cloud", share(nan_cloud));
  voxel.run();
  EXPECT_TRUE(voxel.output<CloudXYZ>("cloud")->empty());
}

TEST(VoxelDownsample, FailsInsteadOfSilentlyReturningTheInputOnOverflow) {
  // 100 m at 0.1 mm is 1e6 voxels per axis, 1e18 in all: far beyond VoxelGrid's int32 index.
  CloudXYZ cloud;
  cloud.push_back(pcl::PointXYZ(0, 0, 0));
  cloud.push_back(pcl::PointXYZ(100, 100, 100));
  NodeHarness voxel(node_registry(), "cloud.voxel_downsample", "{leaf_m: 0.0001}");
  voxel.feed("cloud", share(cloud));
  try {
    voxel.run();
    FAIL() << "overflow not detected";
  } catch (const graph::NodeError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("leaf_m 0.0001 m is too small"), std::string::npos) << message;
    EXPECT_NE(message.find("100 100 100"), std::string::npos) << message;  // the extent
  }
}

TEST(VoxelDownsample, RejectsLeafOutsideItsRange) {
  EXPECT_THROW(NodeHarness(node_registry(), "cloud.voxel_downsample", "{leaf_m: 0}"),
               graph::ConfigError);
}

// --- transform -------------------------------------------------------------------------------

TEST(Transform, AppliesThePoseAndItsInverse) {
  auto pose = std::make_shared<const Pose>(Pose{pose_from_xyz_rpy_deg({1, 2, 3, 0, 0, 90})});
  CloudXYZI cloud;
  pcl::PointXYZI p;
  p.x = 1;
  p.y = 0;
  p.z = 0;
  p.intensity = 7;
  cloud.push_back(p);
  NodeHarness transform(node_registry(), "cloud.transform");
  transform.feed("cloud", share(cloud)).feed("transform", pose);
  transform.run();
  const auto out = transform.output<CloudXYZI>("cloud");
  ASSERT_EQ(out->size(), 1u);
  // yaw 90 deg: (1,0,0) -> (0,1,0), plus (1,2,3). Float output: 1e-6 relative.
  EXPECT_NEAR((*out)[0].x, 1.0f, 1e-6f);
  EXPECT_NEAR((*out)[0].y, 3.0f, 1e-6f);
  EXPECT_NEAR((*out)[0].z, 3.0f, 1e-6f);
  EXPECT_EQ((*out)[0].intensity, 7.0f);

  NodeHarness inverse(node_registry(), "cloud.transform", "{invert: true}");
  inverse.feed("cloud", out).feed("transform", pose);
  inverse.run();
  const auto back = inverse.output<CloudXYZI>("cloud");
  EXPECT_NEAR((*back)[0].x, 1.0f, 1e-6f);
  EXPECT_NEAR((*back)[0].y, 0.0f, 1e-6f);
  EXPECT_NEAR((*back)[0].z, 0.0f, 1e-6f);
}

TEST(Transform, MatchesEigenForAGeneralPose) {
  const Eigen::Isometry3d T = pose_from_xyz_rpy_deg({0.3, -0.2, 1.2, 10, -20, 30});
  CloudXYZ cloud = line_of_points(4, 0.7f);
  NodeHarness transform(node_registry(), "cloud.transform");
  transform.feed("cloud", share(cloud)).feed("transform", std::make_shared<const Pose>(Pose{T}));
  transform.run();
  const auto out = transform.output<CloudXYZ>("cloud");
  ASSERT_EQ(out->size(), 4u);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d expected = T * cloud[i].getVector3fMap().cast<double>();
    EXPECT_NEAR(((*out)[i].getVector3fMap().cast<double>() - expected).norm(), 0, 1e-6);
  }
}

TEST(Transform, KeepsNaNsAndOrganisation) {
  CloudXYZ cloud(2, 2, pcl::PointXYZ(1, 1, 1));
  cloud.at(0, 1) = pcl::PointXYZ(kNaN, kNaN, kNaN);
  cloud.is_dense = false;
  NodeHarness transform(node_registry(), "cloud.transform");
  transform.feed("cloud", share(cloud))
      .feed("transform",
            std::make_shared<const Pose>(Pose{pose_from_xyz_rpy_deg({0, 0, 1, 0, 0, 0})}));
  transform.run();
  const auto out = transform.output<CloudXYZ>("cloud");
  EXPECT_EQ(out->width, 2u);
  EXPECT_EQ(out->height, 2u);
  EXPECT_TRUE(std::isnan(out->at(0, 1).z));
  EXPECT_NEAR(out->at(1, 1).z, 2.0f, 1e-6f);

  transform.feed("cloud", share(CloudXYZ()));
  transform.run();
  EXPECT_TRUE(transform.output<CloudXYZ>("cloud")->empty());
}

TEST(CloudNodes, DeclareSameTypeOutputsAndExamples) {
  for (const char* type : {"cloud.crop_box", "cloud.voxel_downsample", "cloud.transform"}) {
    const graph::NodeSpec& spec = *node_registry().find(type);
    ASSERT_EQ(spec.outputs.size(), 1u) << type;
    EXPECT_EQ(spec.outputs[0].same_as, "cloud") << type;
    EXPECT_NE(spec.example.find(std::string("type: ") + type), std::string::npos) << type;
  }
}

}  // namespace
}  // namespace lintel
