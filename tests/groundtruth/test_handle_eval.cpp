// Handles in view (lintel eval --metrics handles): detection within the match radius, errors
// and lever-axis errors by viewing distance, and false handles on frames without a visible
// handle, on a hand-made scene.
#include <gtest/gtest.h>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using Eigen::Vector3d;

const Vector3d kDoor(3, 0, 1), kFacing(-1, 0, 0), kHandle(3, 0.35, 1.0);

// The scene's sensor ("cloud") stands 1 m above the base, so a base at (x, 0.35, 0) puts the
// camera 3 - x from the grasp point. handles_in_view lists the door's handle for frames 0-2.
struct Case {
  double base_x;
  bool in_view;
};
const std::vector<Case> kCases = {
    {2.5, true}, {2.2, true}, {1.5, true}, {1.0, false}, {1.0, false}};

std::filesystem::path handle_scene(const std::filesystem::path& folder) {
  GtScene scene;
  scene.add_door(
      "door0", kDoor, kFacing, 0.9, 2.0, "closed",
      {{"position", vec(kHandle)}, {"axis", {0, 1, 0}}, {"type", "lever"}, {"side", "pull"}});
  for (std::size_t f = 0; f < kCases.size(); ++f) {
    scene.add_frame(static_cast<int>(f), Vector3d(kCases[f].base_x, 0.35, 0), 0, {{"door0", 0.5}});
    if (f == 0) {  // the sensor turned 90 deg about z (world x -> its -y), same origin
      const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
      scene.frames[f]["sensors"]["cloud"]["T_world_sensor"]["quat_xyzw"] = {q.x(), q.y(), q.z(),
                                                                            q.w()};
    }
    scene.frames[f]["handles_in_view"] = {
        {"cloud", kCases[f].in_view ? nlohmann::json::array({"door0"}) : nlohmann::json::array()}};
  }
  return scene.write(folder);
}

nlohmann::json handle_in_base(const Vector3d& world, std::size_t frame, const Vector3d& axis) {
  nlohmann::json h = handle(world - Vector3d(kCases[frame].base_x, 0.35, 0));
  h["axis"] = vec(axis);
  return h;
}

TEST(HandleEval, FoundWithinTenCentimetresByDistanceBandWithLeverAxisAndFalseHandles) {
  TempDir dir;
  const auto gt = handle_scene(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (std::size_t f = 0; f < kCases.size(); ++f) lines.push_back(result_line(static_cast<int>(f)));
  // 0.5 m: 1 cm off, axis right. 0.8 m: 12 cm off, not found (and unmatched). 1.5 m: 3 cm off,
  // the lever the wrong way round (180 deg). Frame 3 (no handle visible): a false handle.
  lines[0]["handles"].push_back(handle_in_base(kHandle + Vector3d(0, 0, 0.01), 0, {0, 1, 0}));
  lines[1]["handles"].push_back(handle_in_base(kHandle + Vector3d(0, 0.12, 0), 1, {0, 1, 0}));
  lines[2]["handles"].push_back(handle_in_base(kHandle + Vector3d(0, 0.03, 0), 2, {0, -1, 0}));
  lines[3]["handles"].push_back(handle_in_base(Vector3d(3, -0.4, 1.0), 3, {0, 1, 0}));
  // Sides (levers): frame 0's camera turned 90 deg left about z sees the lever's axis (world +y)
  // along its own +x, i.e. pointing right, so "left" is wrong; frame 2's (unturned) sees it along
  // its y: x = 0, which counts as right.
  lines[0]["handles"][0]["side"] = "left";
  lines[2]["handles"][0]["side"] = "right";
  groundtruth::EvalOptions options;
  options.metrics = {"handles"};
  const auto result =
      groundtruth::evaluate(gt.string(), write_results(dir.path(), lines).string(), options);
  const auto& j = result.json["handles"];
  EXPECT_EQ(j["frames"], 5);
  EXPECT_EQ(j["frames_without_handle"], 2);
  EXPECT_EQ(j["frames_without_handle_with_false_handle"], 1);
  EXPECT_EQ(j["predictions"], 4);
  EXPECT_EQ(j["unmatched_predictions"], 2);
  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : j["bands"])
    if (row["type"] == "all") rows[row["band"].get<std::string>()] = row;
  ASSERT_TRUE(rows.count("0.3-1 m") && rows.count("1-2 m") && rows.count("all")) << j.dump(2);
  EXPECT_EQ(rows["0.3-1 m"]["handles"], 2);
  EXPECT_EQ(rows["0.3-1 m"]["found"], 1);
  EXPECT_NEAR(rows["0.3-1 m"]["median_error_m"].get<double>(), 0.01, 1e-9);
  EXPECT_NEAR(rows["0.3-1 m"]["median_lever_axis_deg"].get<double>(), 0.0, 1e-6);
  EXPECT_EQ(rows["1-2 m"]["found"], 1);
  EXPECT_NEAR(rows["1-2 m"]["median_lever_axis_deg"].get<double>(), 180.0, 1e-6);
  EXPECT_EQ(rows["all"]["handles"], 3);
  EXPECT_EQ(rows["all"]["found"], 2);
  EXPECT_EQ(rows["all"]["within_caging"], 2);  // 1 cm vertical, 3 cm lateral
  EXPECT_NEAR(rows["all"]["median_error_m"].get<double>(), 0.02, 1e-9);
  EXPECT_EQ(rows["all"]["levers_with_side"], 2);
  EXPECT_EQ(rows["all"]["lever_side_right"], 1);
  EXPECT_NE(result.markdown.find("| 0.3-1 m | all | 2 | 1 | 50.0 | 1.00 |"), std::string::npos)
      << result.markdown;
  EXPECT_NE(result.markdown.find("false handles): 1 (50.0 %)"), std::string::npos)
      << result.markdown;
}

// A door pipeline's handle (doors[].handle, e.g. fusion.measure_door's box-based centre) is
// scored as a reported handle too; a failed frame reports none.
TEST(HandleEval, DoorHandlesCountAndFailedFramesReportNone) {
  TempDir dir;
  const auto gt = handle_scene(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (std::size_t f = 0; f < kCases.size(); ++f) lines.push_back(result_line(static_cast<int>(f)));
  lines[0]["doors"].push_back(door(kDoor - Vector3d(2.5, 0.35, 0), kFacing, 0.9, 2.0,
                                   handle_in_base(kHandle, 0, {0, 1, 0})));
  lines[1] = {{"frame", 1}, {"t", 0.1}, {"source", ""}, {"error", "no depth"}};
  groundtruth::EvalOptions options;
  options.metrics = {"handles"};
  const auto result =
      groundtruth::evaluate(gt.string(), write_results(dir.path(), lines).string(), options);
  for (const auto& row : result.json["handles"]["bands"])
    if (row["band"] == "all" && row["type"] == "all") {
      EXPECT_EQ(row["handles"], 3);
      EXPECT_EQ(row["found"], 1);
      EXPECT_NEAR(row["median_error_m"].get<double>(), 0.0, 1e-9);
    }
}

// Without handles_in_view for the camera nothing is scored, and the report says so.
TEST(HandleEval, GroundTruthWithoutHandlesInViewIsReportedNotScored) {
  TempDir dir;
  GtScene scene;
  scene.add_door("door0", kDoor, kFacing, 0.9, 2.0, "closed",
                 {{"position", vec(kHandle)}, {"axis", {0, 1, 0}}, {"type", "lever"}});
  scene.add_frame(0, Vector3d(2.5, 0.35, 0), 0, {{"door0", 0.5}});
  const auto gt = scene.write(dir.path() / "gt");
  groundtruth::EvalOptions options;
  options.metrics = {"handles"};
  const auto result = groundtruth::evaluate(
      gt.string(), write_results(dir.path(), {result_line(0)}).string(), options);
  EXPECT_EQ(result.json["handles"]["frames"], 0);
  EXPECT_NE(result.markdown.find("lists no handles_in_view for `cloud`"), std::string::npos)
      << result.markdown;
}

}  // namespace
}  // namespace lintel::testing
