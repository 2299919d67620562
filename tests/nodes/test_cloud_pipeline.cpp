// pipelines/examples/cloud_planes.yaml end to end on a hand-made room scan (floor z = 0 and a
// wall at x = 2 m, 5 mm noise): it validates, runs every frame without failure, and the
// results' `cloud` field (the wall inliers) lies on the wall.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "graph/executor.hpp"
#include "graph/pipeline.hpp"
#include "graph/validator.hpp"
#include "node_test_utils.hpp"

namespace lintel {
namespace {

TEST(CloudPlanesPipeline, FindsTheWallOfARoomScan) {
  testing::TempDir dir;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0, 1);
  std::normal_distribution<float> noise(0, 0.005f);
  CloudXYZ scan;
  for (int i = 0; i < 20000; ++i)  // floor in front of the robot, x in [0.5, 2], y in [-2, 2]
    scan.push_back(pcl::PointXYZ(0.5f + 1.5f * u(rng), -2 + 4 * u(rng), noise(rng)));
  for (int i = 0; i < 15000; ++i)  // wall x = 2, y in [-2, 2], z in [0, 2.4]
    scan.push_back(pcl::PointXYZ(2 + noise(rng), -2 + 4 * u(rng), 2.4f * u(rng)));
  const auto pcd = dir.path() / "scan.pcd";
  ASSERT_EQ(pcl::io::savePCDFileBinary(pcd.string(), scan), 0);
  const auto results = dir.path() / "results.jsonl";

  graph::LoadOptions options;
  options.outputs_sink_type = "io.jsonl_sink";
  const graph::Loc loc{"test", 0, 0};
  options.outputs_params.push_back({"path", YAML::Node(results.string()), loc, loc});
  options.overrides.push_back({"", "path", YAML::Node(pcd.string()), loc});
  graph::Diagnostics diagnostics;
  const auto doc =
      graph::load_pipeline(std::string(LINTEL_SOURCE_DIR) + "/pipelines/examples/cloud_planes.yaml",
                           options, diagnostics);
  const auto plan = graph::validate(doc, testing::node_registry(), diagnostics);
  ASSERT_TRUE(plan && !diagnostics.has_errors()) << diagnostics.format();

  graph::Executor executor(*plan, {});
  const graph::RunReport report = executor.run();
  ASSERT_TRUE(report.ok()) << report.failed_frames << " failed frames";

  std::ifstream in(results);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto cloud = nlohmann::json::parse(line).at("cloud");
  // The 3 cm voxel grid has (4 / 0.03) x (2.4 / 0.03) = 10,667 cells on the wall; 15,000
  // uniform points occupy 10,667 (1 - exp(-15000 / 10667)) = 8,050 of them. The floor fit
  // takes the wall's bottom 3 cm (1.25 %), statistical outlier removal a few more.
  EXPECT_GT(cloud.at("points").get<int>(), 7500);
  EXPECT_LT(cloud.at("points").get<int>(), 8300);
  // Inliers lie within the 3 cm threshold of x = 2 (noise 5 mm; voxel centroids average it).
  EXPECT_NEAR(cloud.at("min")[0].get<double>(), 2.0, 0.03);
  EXPECT_NEAR(cloud.at("max")[0].get<double>(), 2.0, 0.03);
  EXPECT_GT(cloud.at("max")[2].get<double>(), 2.3);
}

}  // namespace
}  // namespace lintel
