// doorway.detect through graph::NodeHarness: ports, params, the sensor pose input, bad input.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>

#include "graph/diagnostics.hpp"
#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "nodes/register_all.hpp"
#include "scene_cloud.hpp"

namespace lintel::doorway {
namespace {

std::shared_ptr<const CloudXYZ> doorway_scene() {
  auto boxes = testing::wall_with_opening(3.0, -0.45, 0.45);
  boxes.push_back({{6.5, 0, 1.3}, {0.06, 6, 1.3}});
  testing::Camera camera;
  camera.range_sigma_m = 0.003;
  return std::make_shared<const CloudXYZ>(testing::render(boxes, camera));
}

TEST(DetectNode, FindsTheDoorwayAndFacesTheSensor) {
  graph::NodeHarness node(all_nodes(), "doorway.detect");
  node.feed("cloud", doorway_scene());
  node.run();
  const auto doorways = node.output<Doorways>("doorways");
  ASSERT_EQ(doorways->size(), 1u);
  EXPECT_NEAR((*doorways)[0].center.x(), 3.0, 0.03);
  EXPECT_NEAR((*doorways)[0].normal.x(), -1.0, 1e-3);

  // A sensor pose behind the wall flips the normal (it faces the sensor) and, seen from there,
  // the wall in between blocks the line of sight except through the opening itself.
  Pose behind;
  behind.T.translation() = Eigen::Vector3d(5.0, 0.0, 0.9);
  node.feed("T_base_sensor", std::make_shared<const Pose>(behind));
  node.run();
  const auto flipped = node.output<Doorways>("doorways");
  ASSERT_EQ(flipped->size(), 1u);
  EXPECT_NEAR((*flipped)[0].normal.x(), 1.0, 1e-3);
}

TEST(DetectNode, AcceptsIntensityClouds) {
  const auto xyz = doorway_scene();
  auto xyzi = std::make_shared<CloudXYZI>();
  for (const auto& p : *xyz) {
    pcl::PointXYZI q;
    q.x = p.x, q.y = p.y, q.z = p.z, q.intensity = 1;
    xyzi->push_back(q);
  }
  graph::NodeHarness node(all_nodes(), "doorway.detect");
  node.feed("cloud", std::shared_ptr<const CloudXYZI>(xyzi));
  node.run();
  EXPECT_EQ(node.output<Doorways>("doorways")->size(), 1u);
}

TEST(DetectNode, EmptyAndNaNCloudsGiveAnEmptyList) {
  graph::NodeHarness node(all_nodes(), "doorway.detect");
  node.feed("cloud", std::make_shared<const CloudXYZ>());
  node.run();
  EXPECT_TRUE(node.output<Doorways>("doorways")->empty());
  auto nan_cloud = std::make_shared<CloudXYZ>(640, 480);
  for (auto& p : *nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  node.feed("cloud", std::shared_ptr<const CloudXYZ>(nan_cloud));
  node.run();
  EXPECT_TRUE(node.output<Doorways>("doorways")->empty());
}

TEST(DetectNode, InconsistentParamsAreReported) {
  try {
    graph::NodeHarness node(all_nodes(), "doorway.detect", "{min_width_m: 1.5, max_width_m: 1.0}");
    FAIL() << "expected an error";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("min_width_m"), std::string::npos);
  }
  EXPECT_THROW(graph::NodeHarness(all_nodes(), "doorway.detect", "{stripe_height_m: 2.5}"),
               graph::NodeError);
  EXPECT_ANY_THROW(graph::NodeHarness(all_nodes(), "doorway.detect", "{delta_m: -1}"));
}

TEST(DetectNode, SpecHasAnExampleAndDocumentsEveryParam) {
  const graph::NodeSpec* spec = all_nodes().find("doorway.detect");
  ASSERT_NE(spec, nullptr);
  EXPECT_NE(spec->example.find("doorway.detect"), std::string::npos);
  for (const auto& param : spec->params) EXPECT_FALSE(param.doc.empty()) << param.name;
}

}  // namespace
}  // namespace lintel::doorway
