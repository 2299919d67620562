// Doorway rates (wheelchair paper, Table I) on hand-made scenes whose numbers are known.
#include <gtest/gtest.h>

#include <cmath>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using Eigen::Vector3d;
using groundtruth::EvalOptions;
using groundtruth::evaluate;

const Vector3d kCentre(3, 0, 0), kNormal(1, 0, 0);

// One empty opening 3 m straight ahead, seen in every frame.
GtScene single_doorway(int frames) {
  GtScene scene;
  scene.add_doorway("doorway0", kCentre, kNormal, 0.9);
  for (int f = 0; f < frames; ++f) scene.add_frame(f, Vector3d::Zero(), 0, {{"doorway0", 1.0}});
  return scene;
}

TEST(DoorwayEval, EightOfTenFoundOneFalsePositive) {
  TempDir dir;
  const auto gt = single_doorway(10).write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 10; ++f) {
    auto line = result_line(
        f, "cloud/" + std::string(f < 10 ? "00000" : "0000") + std::to_string(f) + ".pcd");
    // Base frame = world here (robot at the origin); a small, tolerated error.
    if (f < 8) line["doorways"].push_back(doorway(kCentre + Vector3d(0.1, 0.05, 0), kNormal));
    if (f == 2) line["doorways"].push_back(doorway(Vector3d(0, 3, 0), Vector3d(0, 1, 0)));
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& total = result.json["doorways"]["total"];
  EXPECT_EQ(total["observations"], 10);
  EXPECT_EQ(total["true_positives"], 8);
  EXPECT_DOUBLE_EQ(total["true_positive_rate"].get<double>(), 0.8);
  EXPECT_EQ(total["false_positives"], 1);
  EXPECT_DOUBLE_EQ(total["false_positive_rate"].get<double>(), 0.1);
  // One row: offset 0 deg, distance 3.0-3.5 m (sensor at the base origin, doorway 3 m ahead).
  ASSERT_EQ(result.json["doorways"]["by_configuration"].size(), 1u);
  const auto& row = result.json["doorways"]["by_configuration"][0];
  EXPECT_EQ(row["configuration"], "test_scene");
  EXPECT_DOUBLE_EQ(row["offset_deg"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(row["distance_m"][0].get<double>(), 3.0);
  EXPECT_NE(result.markdown.find("| test_scene | 0 | 3.0–3.5 | 10 | 8 | 80.0 | 1 | 10.0 |"),
            std::string::npos)
      << result.markdown;
  EXPECT_TRUE(result.warnings.empty());
}

TEST(DoorwayEval, ClosedDoorIsNotAnObservationAndFindingItIsAFalsePositive) {
  TempDir dir;
  GtScene scene;
  scene.add_door("open", Vector3d(3, 0.45, 1), Vector3d(0, 1, 0), 0.9, 2.0, "open");
  scene.add_door("shut", Vector3d(3, -2, 1), Vector3d(-1, 0, 0), 0.9, 2.0, "closed");
  scene.add_doorway("dw_open", Vector3d(3, 0, 0), kNormal, 0.9, "open");
  scene.add_doorway("dw_shut", Vector3d(3, -2, 0), kNormal, 0.9, "shut");
  for (int f = 0; f < 5; ++f)
    scene.add_frame(f, Vector3d::Zero(), 0,
                    {{"dw_open", 1.0}, {"dw_shut", 1.0}, {"open", 0.8}, {"shut", 1.0}});
  const auto gt = scene.write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 5; ++f) {
    auto line = result_line(f);
    line["doorways"].push_back(doorway(Vector3d(3, 0, 0), kNormal));
    line["doorways"].push_back(doorway(Vector3d(3, -2, 0), kNormal));
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& j = result.json["doorways"];
  EXPECT_EQ(j["total"]["observations"], 5);
  EXPECT_EQ(j["total"]["true_positives"], 5);
  EXPECT_EQ(j["total"]["false_positives"], 5);
  EXPECT_EQ(j["closed_door_false_positives"], 5);
}

TEST(DoorwayEval, AjarAndBarelyVisibleDoorwaysAreIgnored) {
  TempDir dir;
  GtScene scene;
  scene.add_door("ajar", Vector3d(3, 0.4, 1), Vector3d(-1, 0, 0), 0.9, 2.0, "ajar");
  scene.add_doorway("dw_ajar", Vector3d(3, 0, 0), kNormal, 0.9, "ajar");
  scene.add_doorway("dw_far", Vector3d(3, 3, 0), kNormal, 0.9);
  scene.add_frame(0, Vector3d::Zero(), 0, {{"dw_ajar", 1.0}, {"dw_far", 0.2}});
  const auto gt = scene.write(dir.path() / "gt");
  auto line = result_line(0);
  line["doorways"].push_back(doorway(Vector3d(3, 0, 0), kNormal));
  line["doorways"].push_back(doorway(Vector3d(3, 3, 0), kNormal));
  const auto result = evaluate(gt.string(), write_results(dir.path(), {line}).string(), {});
  EXPECT_EQ(result.json["doorways"]["total"]["observations"], 0);
  EXPECT_EQ(result.json["doorways"]["total"]["false_positives"], 0);
}

TEST(DoorwayEval, CentreAndNormalTolerances) {
  TempDir dir;
  const auto gt = single_doorway(4).write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  const double a = 40 * M_PI / 180;
  const std::vector<nlohmann::json> predictions = {
      doorway(kCentre + Vector3d(0, 0.29, 0), kNormal),         // found
      doorway(kCentre + Vector3d(0, 0.31, 0), kNormal),         // too far: FP
      doorway(kCentre, Vector3d(std::cos(a), std::sin(a), 0)),  // normal 40 deg: FP
      doorway(kCentre + Vector3d(0, 0, 0.5), -kNormal)};  // flipped normal, height ignored: found
  for (int f = 0; f < 4; ++f) {
    auto line = result_line(f);
    line["doorways"].push_back(predictions[f]);
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& total = result.json["doorways"]["total"];
  EXPECT_EQ(total["true_positives"], 2);
  EXPECT_EQ(total["false_positives"], 2);
  const auto& observations = result.json["doorways"]["observations"];
  EXPECT_TRUE(observations[0]["found"].get<bool>());
  EXPECT_FALSE(observations[1]["found"].get<bool>());
  EXPECT_FALSE(observations[2]["found"].get<bool>());
  EXPECT_TRUE(observations[3]["found"].get<bool>());
}

TEST(DoorwayEval, OffsetAngleAndDistanceBinsFollowTheViewpoint) {
  TempDir dir;
  GtScene scene;
  scene.add_doorway("doorway0", Vector3d::Zero(), kNormal, 0.9);
  // Viewpoints on circles around the doorway, on its approach side (-x), looking at it.
  const std::vector<std::pair<double, double>> views = {{0, 2.2}, {30, 2.2}, {60, 4.1}, {75, 1.8}};
  for (std::size_t k = 0; k < views.size(); ++k) {
    const double angle = views[k].first * M_PI / 180, r = views[k].second;
    const Vector3d at(-r * std::cos(angle), r * std::sin(angle), 0);
    scene.add_frame(static_cast<int>(k), at, -views[k].first, {{"doorway0", 1.0}});
  }
  const auto gt = scene.write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (std::size_t k = 0; k < views.size(); ++k) {
    auto line = result_line(static_cast<int>(k));
    line["frame_id"] = "world";
    if (k != 2) line["doorways"].push_back(doorway(Vector3d(0.05, 0, 0), kNormal));
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& obs = result.json["doorways"]["observations"];
  ASSERT_EQ(obs.size(), 4u);
  for (std::size_t k = 0; k < views.size(); ++k) {
    EXPECT_NEAR(obs[k]["offset_deg"].get<double>(), views[k].first, 1e-6);
    EXPECT_NEAR(obs[k]["distance_m"].get<double>(), views[k].second, 1e-6);
  }
  const auto& by_offset = result.json["doorways"]["by_offset"];
  ASSERT_EQ(by_offset.size(), 4u);
  EXPECT_DOUBLE_EQ(by_offset[2]["offset_deg"].get<double>(), 60.0);
  EXPECT_EQ(by_offset[2]["true_positives"], 0);
  EXPECT_EQ(by_offset[3]["true_positives"], 1);
  const auto& by_distance = result.json["doorways"]["by_distance"];
  ASSERT_EQ(by_distance.size(), 3u);  // 1.5-2.0, 2.0-2.5 (two views), 4.0-4.5
  EXPECT_EQ(by_distance[1]["observations"], 2);
}

TEST(DoorwayEval, FailedFramesCountAsMissesAndMissingFramesAreWarned) {
  TempDir dir;
  const auto gt = single_doorway(4).write(dir.path() / "gt");
  auto found = result_line(0);
  found["doorways"].push_back(doorway(kCentre, kNormal));
  const nlohmann::json failed = {{"frame", 1},
                                 {"t", 0.1},
                                 {"source", "cloud/000001.pcd"},
                                 {"error", "node 'walls' frame 1: RANSAC found no plane"}};
  auto empty = result_line(2);
  const auto result =
      evaluate(gt.string(), write_results(dir.path(), {found, failed, empty}).string(), {});
  EXPECT_EQ(result.json["doorways"]["total"]["observations"], 3);
  EXPECT_EQ(result.json["doorways"]["total"]["true_positives"], 1);
  ASSERT_EQ(result.warnings.size(), 2u);
  EXPECT_NE(result.warnings[0].find("results.jsonl:2: frame 1 failed"), std::string::npos);
  EXPECT_NE(result.warnings[0].find("RANSAC found no plane"), std::string::npos);
  EXPECT_NE(result.warnings[1].find("1 of 4 ground-truth frames have no results line"),
            std::string::npos);
  EXPECT_NE(result.markdown.find("## Warnings"), std::string::npos);
}

}  // namespace
}  // namespace lintel::testing
