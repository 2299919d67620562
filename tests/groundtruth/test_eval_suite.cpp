// Several runs scored as one table (`lintel eval --gt A --pred a --gt B --pred b`): rows per
// scenario, totals over all runs, door ids kept apart per scenario.
#include <gtest/gtest.h>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using Eigen::Vector3d;
using groundtruth::EvalRun;

const Vector3d kCentre(3, 0, 0), kNormal(1, 0, 0);

std::string cloud_file(int frame) {
  return "cloud/00000" + std::to_string(frame) + ".pcd";
}

// A scene with one open doorway in view for `frames` frames, found in the first `found`.
EvalRun doorway_run(const std::filesystem::path& dir, const std::string& scenario, int frames,
                    int found) {
  GtScene scene;
  scene.scenario = scenario;
  scene.add_doorway("doorway0", kCentre, kNormal, 0.9);
  for (int f = 0; f < frames; ++f) scene.add_frame(f, Vector3d::Zero(), 0, {{"doorway0", 1.0}});
  const auto gt = scene.write(dir / scenario);
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < frames; ++f) {
    auto line = result_line(f, cloud_file(f));
    if (f < found) line["doorways"].push_back(doorway(kCentre, kNormal));
    lines.push_back(line);
  }
  return {gt.string(), write_results(dir, lines, scenario + ".jsonl").string()};
}

TEST(EvalSuite, DoorwayRowsPerScenarioAndPooledTotal) {
  TempDir dir;
  const std::vector<EvalRun> runs = {doorway_run(dir.path(), "grid_a", 4, 4),
                                     doorway_run(dir.path(), "grid_b", 6, 3)};
  const auto result = groundtruth::evaluate(runs, {});
  const auto& doorways = result.json["doorways"];
  EXPECT_EQ(doorways["total"]["observations"], 10);
  EXPECT_EQ(doorways["total"]["true_positives"], 7);
  ASSERT_EQ(doorways["by_configuration"].size(), 2u);
  EXPECT_EQ(doorways["by_configuration"][0]["configuration"], "grid_a");
  EXPECT_EQ(doorways["by_configuration"][1]["true_positives"], 3);
  // Both scenarios share the 0 deg, 3.0-3.5 m bin: pooled there.
  ASSERT_EQ(doorways["by_offset"].size(), 1u);
  EXPECT_EQ(doorways["by_offset"][0]["observations"], 10);
  EXPECT_EQ(result.json["runs"].size(), 2u);
  EXPECT_NE(result.markdown.find("| grid_b | 0 | 3.0–3.5 | 6 | 3 | 50.0 | 0 | 0.0 |"),
            std::string::npos)
      << result.markdown;
}

TEST(EvalSuite, DoorIdsArePrefixedWithTheScenario) {
  TempDir dir;
  std::vector<EvalRun> runs;
  for (const std::string scenario : {"laser_a", "laser_b"}) {
    GtScene scene;
    scene.scenario = scenario;
    scene.add_door("door0", kCentre, kNormal, 0.9, 2.0, "closed");
    scene.add_frame(0, Vector3d::Zero(), 0, {{"door0", 1.0}});
    const auto gt = scene.write(dir.path() / scenario);
    auto line = result_line(0, cloud_file(0));
    if (scenario == "laser_a") line["doors"].push_back(door(kCentre, kNormal, 0.9, 2.0));
    runs.push_back({gt.string(), write_results(dir.path(), {line}, scenario + ".jsonl").string()});
  }
  const auto result = groundtruth::evaluate(runs, {});
  const auto& doors = result.json["doors"];
  EXPECT_EQ(doors["total"]["scans"], 2);
  EXPECT_EQ(doors["total"]["door_found"], 1);
  EXPECT_TRUE(doors["errors"].contains("laser_a/door0"));
  EXPECT_TRUE(doors["errors"].contains("laser_b/door0"));
  EXPECT_NE(result.markdown.find("### laser_b/door0 (closed)\n\nNever found."), std::string::npos)
      << result.markdown;
}

TEST(EvalSuite, MetricsSelectTheSections) {
  TempDir dir;
  GtScene scene;
  scene.add_door("door0", kCentre, kNormal, 0.9, 2.0, "open");
  scene.add_doorway("doorway0", kCentre, kNormal, 0.9, "door0");
  scene.add_frame(0, Vector3d::Zero(), 0, {{"door0", 1.0}, {"doorway0", 1.0}});
  const auto gt = scene.write(dir.path() / "scene");
  const auto pred = write_results(dir.path(), {result_line(0, cloud_file(0))});
  groundtruth::EvalOptions options;
  options.metrics = {"doorways"};
  const auto only_doorways = groundtruth::evaluate(gt.string(), pred.string(), options);
  EXPECT_TRUE(only_doorways.json.contains("doorways"));
  EXPECT_FALSE(only_doorways.json.contains("doors"));
  EXPECT_EQ(only_doorways.markdown.find("## Doors and handles"), std::string::npos);
  options.metrics = {"doorz"};
  EXPECT_THROW(groundtruth::evaluate(gt.string(), pred.string(), options), groundtruth::EvalError);
}

TEST(EvalSuite, ImageLabelGroundTruthIsRefusedInASuite) {
  TempDir dir;
  const EvalRun good = doorway_run(dir.path(), "grid_a", 2, 2);
  const std::vector<EvalRun> runs = {good, {dir.path().string(), good.pred}};
  EXPECT_THROW(groundtruth::evaluate(runs, {}), groundtruth::EvalError);
}

}  // namespace
}  // namespace lintel::testing
