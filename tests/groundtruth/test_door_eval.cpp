// Door found / handle within the caging tolerance (laser paper, section VI) and door-state
// errors over frames (Kalman thesis, chapter 3) on hand-made scenes.
#include <gtest/gtest.h>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using Eigen::Vector3d;
using groundtruth::evaluate;

// A closed door 3 m ahead facing the robot; lever handle 0.35 m left of the centre.
const Vector3d kDoor(3, 0, 1), kFacing(-1, 0, 0), kHandle(3, 0.35, 1.0);

GtScene door_scene(int frames, double visible = 0.9) {
  GtScene scene;
  scene.scenario = "laser_closed";
  scene.add_door(
      "door0", kDoor, kFacing, 0.9, 2.0, "closed",
      {{"position", vec(kHandle)}, {"axis", {0, 1, 0}}, {"type", "lever"}, {"side", "pull"}});
  for (int f = 0; f < frames; ++f) scene.add_frame(f, Vector3d::Zero(), 0, {{"door0", visible}});
  return scene;
}

TEST(DoorEval, HandleWithinCagingToleranceVerticalThreeLateralThreeAndAHalfCm) {
  TempDir dir;
  const auto gt = door_scene(5).write(dir.path() / "gt");
  // Lateral = along the leaf, horizontal: here world y. Depth (x) is not part of the tolerance.
  const std::vector<Vector3d> handle_errors = {
      {0, 0.04, 0.02},    // 2 cm vertical, 4 cm lateral: outside
      {0, 0.03, 0.02},    // 2 cm, 3 cm: within
      {0.01, 0, -0.02},   // 1 cm depth, 2 cm vertical: within
      {0, 0, 0.035},      // 3.5 cm vertical: outside
      {0, 0.035, 0.03}};  // exactly 3 cm and 3.5 cm (up to rounding): within, the limits count
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 5; ++f) {
    auto line = result_line(f);
    line["doors"].push_back(door(kDoor, kFacing, 0.9, 2.0, handle(kHandle + handle_errors[f])));
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& total = result.json["doors"]["total"];
  EXPECT_EQ(total["scans"], 5);
  EXPECT_EQ(total["door_found"], 5);
  EXPECT_EQ(total["handle_found"], 5);
  EXPECT_EQ(total["handle_within_tolerance"], 3);
  const auto& obs = result.json["doors"]["observations"];
  EXPECT_FALSE(obs[0]["handle_within_tolerance"].get<bool>());
  EXPECT_NEAR(obs[0]["handle_vertical_m"].get<double>(), 0.02, 1e-9);
  EXPECT_NEAR(obs[0]["handle_lateral_m"].get<double>(), 0.04, 1e-9);
  EXPECT_TRUE(obs[1]["handle_within_tolerance"].get<bool>());
  EXPECT_TRUE(obs[2]["handle_within_tolerance"].get<bool>());
  EXPECT_NEAR(obs[2]["handle_depth_m"].get<double>(), 0.01, 1e-9);
  EXPECT_FALSE(obs[3]["handle_within_tolerance"].get<bool>());
  EXPECT_TRUE(obs[4]["handle_within_tolerance"].get<bool>());
  EXPECT_NE(
      result.markdown.find("| laser_closed | closed | 5 | 5 | 100.0 | 5 | 5 | 100.0 | 3 | 60.0 |"),
      std::string::npos)
      << result.markdown;
}

// The laser paper's handle target counts scans whose handle got >= 10 returns; the simulator
// writes the count as frames[].handle_hits.
TEST(DoorEval, WellHitHandleColumnsCountOnlyScansWithEnoughReturns) {
  TempDir dir;
  GtScene scene = door_scene(4);
  const std::vector<int> hits = {3, 10, 25, 40};
  for (int f = 0; f < 4; ++f) scene.frames[f]["handle_hits"] = {{"door0", hits[f]}};
  const auto gt = scene.write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 4; ++f) {
    auto line = result_line(f);
    // Frame 0 (3 returns) misses; frame 3 is 5 cm off laterally.
    const Vector3d error = f == 3 ? Vector3d(0, 0.05, 0) : Vector3d::Zero();
    line["doors"].push_back(
        door(kDoor, kFacing, 0.9, 2.0, f == 0 ? nullptr : handle(kHandle + error)));
    lines.push_back(line);
  }
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& total = result.json["doors"]["total"];
  EXPECT_EQ(total["handle_within_tolerance"], 2);
  EXPECT_EQ(total["well_hit_handle"], 3);
  EXPECT_EQ(total["well_hit_handle_within_tolerance"], 2);
  EXPECT_EQ(result.json["doors"]["observations"][0]["handle_hits"], 3);
  EXPECT_NE(result.markdown.find("| 3 | 66.7 |"), std::string::npos) << result.markdown;
}

TEST(DoorEval, BaseFramePredictionsAreMovedByTheTrueBasePose) {
  TempDir dir;
  GtScene scene;
  // Robot at (1, 2) facing world +y: base x = world y.
  const Vector3d world_door(1, 5, 1), world_handle(0.65, 5, 1);
  scene.add_door("door0", world_door, Vector3d(0, -1, 0), 0.9, 2.0, "closed",
                 {{"position", vec(world_handle)}, {"axis", {1, 0, 0}}, {"type", "lever"}});
  scene.add_frame(0, Vector3d(1, 2, 0), 90, {{"door0", 1.0}});
  scene.add_frame(1, Vector3d(1, 2, 0), 90, {{"door0", 1.0}});
  const auto gt = scene.write(dir.path() / "gt");
  auto base = result_line(0, "cloud/000000.pcd");  // frame_id absent = base
  base["doors"].push_back(
      door(Vector3d(3, 0, 1), Vector3d(-1, 0, 0), 0.9, 2.0, handle(Vector3d(3, 0.35, 1))));
  auto world = result_line(1, "cloud/000001.pcd");
  world["frame_id"] = "world";  // same numbers, claimed to be world: wrong place
  world["doors"] = base["doors"];
  const auto result = evaluate(gt.string(), write_results(dir.path(), {base, world}).string(), {});
  const auto& obs = result.json["doors"]["observations"];
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_TRUE(obs[0]["found"].get<bool>());
  EXPECT_NEAR(obs[0]["center_error_m"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(obs[0]["normal_error_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_TRUE(obs[0]["handle_within_tolerance"].get<bool>());
  EXPECT_NEAR(obs[0]["distance_m"].get<double>(), 3.0, 1e-9);  // sensor 1 m up at the base
  EXPECT_FALSE(obs[1]["found"].get<bool>());
  EXPECT_EQ(result.json["doors"]["false_doors"], 1);
}

TEST(DoorEval, DoorStateErrorsOverFrames) {
  TempDir dir;
  const auto gt = door_scene(5).write(dir.path() / "gt");
  const std::vector<double> widths = {1.0, 0.95, 0.88, 0.9};
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 4; ++f) {
    auto line = result_line(f);
    line["doors"].push_back(door(kDoor + Vector3d(0, 0.01 * f, 0), kFacing, widths[f], 2.1,
                                 handle(kHandle + Vector3d(0.01, -0.02, 0.005 * f))));
    lines.push_back(line);
  }
  lines.push_back(result_line(4));  // not found in the last frame
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), {});
  const auto& e = result.json["doors"]["errors"]["door0"];
  EXPECT_EQ(e["width"]["count"], 4);
  EXPECT_NEAR(e["width"]["mean_abs"].get<double>(), (0.1 + 0.05 + 0.02 + 0) / 4, 1e-9);
  EXPECT_NEAR(e["width"]["median_abs"].get<double>(), 0.035, 1e-9);
  EXPECT_NEAR(e["width"]["max_abs"].get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(e["width"]["final"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(e["height"]["mean_abs"].get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(e["centre"]["max_abs"].get<double>(), 0.03, 1e-9);
  EXPECT_NEAR(e["handle x"]["mean_abs"].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(e["handle y"]["final"].get<double>(), -0.02, 1e-9);
  EXPECT_NEAR(e["handle z"]["max_abs"].get<double>(), 0.015, 1e-9);
  EXPECT_EQ(result.json["doors"]["total"]["door_found"], 4);
  EXPECT_EQ(result.json["doors"]["total"]["scans"], 5);
  EXPECT_NE(result.markdown.find("### door0 (closed)"), std::string::npos);
}

TEST(DoorEval, WidthOutsideToleranceIsNotFound) {
  TempDir dir;
  const auto gt = door_scene(2).write(dir.path() / "gt");
  auto ok = result_line(0), wide = result_line(1);
  ok["doors"].push_back(door(kDoor, kFacing, 1.04, 2.0));
  wide["doors"].push_back(door(kDoor, kFacing, 1.06, 2.0));
  const auto result = evaluate(gt.string(), write_results(dir.path(), {ok, wide}).string(), {});
  EXPECT_EQ(result.json["doors"]["total"]["door_found"], 1);
  EXPECT_EQ(result.json["doors"]["total"]["handle_found"], 0);
  EXPECT_EQ(result.json["doors"]["false_doors"], 1);
}

TEST(DoorEval, HandlesReportedOnTheirOwnCount) {
  TempDir dir;
  const auto gt = door_scene(1).write(dir.path() / "gt");
  auto line = result_line(0);
  line["handles"].push_back(handle(kHandle + Vector3d(0, 0.01, 0.01)));
  line["handles"].push_back(handle(Vector3d(0, 0, 0)));  // far away: ignored
  const auto result = evaluate(gt.string(), write_results(dir.path(), {line}).string(), {});
  const auto& total = result.json["doors"]["total"];
  EXPECT_EQ(total["door_found"], 0);
  EXPECT_EQ(total["handle_found"], 1);
  EXPECT_EQ(total["handle_within_tolerance"], 1);
}

TEST(DoorEval, DoorsOutOfViewAreNeitherScansNorFalseDoors) {
  TempDir dir;
  const auto gt = door_scene(1, 0.3).write(dir.path() / "gt");
  auto line = result_line(0);
  line["doors"].push_back(door(kDoor, kFacing, 0.9, 2.0));
  const auto result = evaluate(gt.string(), write_results(dir.path(), {line}).string(), {});
  EXPECT_EQ(result.json["doors"]["total"]["scans"], 0);
  EXPECT_EQ(result.json["doors"]["false_doors"], 0);
}

}  // namespace
}  // namespace lintel::testing
