// pipelines/wheelchair_kinect.yaml end to end through the lintel program: a folder of PCDs
// (one with a doorway, one all NaN) gives one results line per frame, the doorway in the first.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>

#include "scene_cloud.hpp"
#include "tests/helpers.hpp"

namespace lintel::doorway {
namespace {

TEST(WheelchairPipeline, OneResultsLinePerFrameOfAPcdFolder) {
  lintel::testing::TempDir dir;
  const auto input = dir.path() / "clouds";
  std::filesystem::create_directories(input);
  auto boxes = testing::wall_with_opening(3.0, -0.45, 0.45);
  boxes.push_back({{6.5, 0, 1.3}, {0.06, 6, 1.3}});
  testing::Camera camera;
  camera.range_sigma_m = 0.003;
  ASSERT_EQ(pcl::io::savePCDFileBinary((input / "a.pcd").string(), testing::render(boxes, camera)),
            0);
  CloudXYZ nan_cloud(64, 48);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  nan_cloud.is_dense = false;
  ASSERT_EQ(pcl::io::savePCDFileBinary((input / "b.pcd").string(), nan_cloud), 0);

  const auto results = dir.path() / "results.jsonl";
  std::string command = "cd ";
  command += LINTEL_SOURCE_DIR;
  command += " && ";
  command += LINTEL_BINARY;
  command += " run pipelines/wheelchair_kinect.yaml --input ";
  command += input.string();
  command += " --output ";
  command += results.string();
  command += " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  const auto lines = lintel::testing::read_lines(results);
  ASSERT_EQ(lines.size(), 2u);
  const auto first = nlohmann::json::parse(lines[0]);
  const auto second = nlohmann::json::parse(lines[1]);
  EXPECT_EQ(first["source"], "a.pcd");
  ASSERT_EQ(first["doorways"].size(), 1u);
  EXPECT_NEAR(first["doorways"][0]["center"][0].get<double>(), 3.0, 0.03);
  EXPECT_NEAR(first["doorways"][0]["width"].get<double>(), 0.9, 0.03);
  EXPECT_EQ(second["source"], "b.pcd");
  EXPECT_TRUE(second["doorways"].empty());
  EXPECT_FALSE(second.contains("error"));
}

}  // namespace
}  // namespace lintel::doorway
