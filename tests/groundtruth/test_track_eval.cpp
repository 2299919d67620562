// Tracking metric (`lintel eval --metrics tracking`, Kalman thesis 3.5.2, 3.5.3, 3.7.2):
// per-frame and final errors of the tracked door, handle errors in the door's own axes,
// target switches onto an interfering door, lenient reading of the `track` extension, the
// strategies comparison of labelled runs, and the CLI path.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

using Eigen::Vector3d;
using groundtruth::EvalError;
using groundtruth::EvalOptions;
using groundtruth::EvalRun;
using groundtruth::evaluate;

// Target door0 3 m ahead facing the robot (normal -x), lever handle 0.35 m to its side; the
// interfering door1 1.5 m to the left in the same wall. Door frame of door0: normal (-1, 0, 0),
// vertical z, lateral = z x normal = (0, -1, 0).
const Vector3d kDoor(3, 0, 1), kFacing(-1, 0, 0), kHandle(3, 0.35, 1.0);
const Vector3d kOther(3, 1.5, 1), kLateral(0, -1, 0);

GtScene two_door_scene(int frames) {
  GtScene scene;
  scene.scenario = "rgbd_interfering_doors";
  scene.add_door("door0", kDoor, kFacing, 0.9, 2.0, "closed",
                 {{"position", vec(kHandle)}, {"axis", {0, 1, 0}}, {"type", "lever"}});
  scene.add_door("door1", kOther, kFacing, 0.9, 2.0, "closed");
  for (int f = 0; f < frames; ++f)
    scene.add_frame(f, Vector3d::Zero(), 0, {{"door0", 1.0}, {"door1", 1.0}});
  return scene;
}

nlohmann::json track(const std::string& status, const nlohmann::json& iou, int measurements) {
  return {{"status", status},
          {"iou", iou},
          {"measurements", measurements},
          {"strategy", "conservative"},
          {"hinge", "left"},
          {"complete", true},
          {"updated_blocks", {"door", "handle"}}};
}

// A world-frame line whose doors[0] is `door_json` (nullptr: no door yet).
nlohmann::json tracked_line(int frame, const nlohmann::json& door_json) {
  auto line = result_line(frame);
  line["frame_id"] = "world";
  if (!door_json.is_null()) line["doors"].push_back(door_json);
  return line;
}

double num(const nlohmann::json& j) {
  return j.get<double>();
}

TEST(TrackEval, OffsetAlongTheNormalShowsOnTheNormalAxisOnly) {
  TempDir dir;
  const auto gt = two_door_scene(4).write(dir.path() / "gt");
  // 3 cm along the door normal for the handle and the centre; the size 2 cm too wide and
  // 1 cm too low.
  const Vector3d offset = 0.03 * kFacing;
  std::vector<nlohmann::json> lines = {tracked_line(0, nullptr)};
  for (int f = 1; f < 4; ++f) {
    auto d = door(kDoor + offset, kFacing, 0.92, 1.99, handle(kHandle + offset));
    d["track"] =
        track(f == 1 ? "init" : (f == 2 ? "predicted" : "updated"),
              f == 2 ? nlohmann::json(nullptr) : nlohmann::json(0.5 + 0.1 * f), f == 1 ? 1 : 2);
    lines.push_back(tracked_line(f, d));
  }
  EvalOptions options;
  options.metrics = {"tracking"};
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), options);
  const auto& t = result.json["tracking"];
  EXPECT_EQ(t["target"], "door0");
  EXPECT_EQ(t["frames"], 4);
  EXPECT_EQ(t["frames_with_target"], 3);
  EXPECT_EQ(t["frames_updated"], 2);  // init + updated
  EXPECT_EQ(t["statuses"]["predicted"], 1);
  EXPECT_EQ(t["target_switches"], 0);
  EXPECT_EQ(t["iou_frames"], 2);  // the null IoU is left out
  EXPECT_NEAR(num(t["mean_iou"]), (0.6 + 0.8) / 2, 1e-12);
  const auto& final = t["final"];
  EXPECT_NEAR(num(final["handle_normal_m"]), 0.03, 1e-12);
  EXPECT_NEAR(num(final["handle_lateral_m"]), 0.0, 1e-12);
  EXPECT_NEAR(num(final["handle_vertical_m"]), 0.0, 1e-12);
  EXPECT_NEAR(num(final["handle_3d_m"]), 0.03, 1e-12);
  EXPECT_NEAR(num(final["center_m"]), 0.03, 1e-12);
  EXPECT_NEAR(num(final["width_m"]), 0.02, 1e-12);
  EXPECT_NEAR(num(final["height_m"]), -0.01, 1e-12);
  EXPECT_NEAR(num(final["normal_deg"]), 0.0, 1e-9);
  EXPECT_EQ(t["final_frame"], 3);
  EXPECT_TRUE(t["per_frame"][0]["target"] == false);
  EXPECT_TRUE(t["per_frame"][2]["iou"].is_null());
  // No doors section: only tracking was asked for.
  EXPECT_FALSE(result.json.contains("doors"));
  EXPECT_NE(result.markdown.find("Target `door0`: nearest ground-truth door"), std::string::npos)
      << result.markdown;
  // Width 2 cm within the 5 cm target; the handle's 3 cm along the normal misses 2 cm.
  EXPECT_NE(
      result.markdown.find("| width (m) | 3 | 0.020 | 0.020 | 0.020 | 0.020 | ≤ 0.05 | yes |"),
      std::string::npos)
      << result.markdown;
  EXPECT_NE(result.markdown.find("| normal | 0.030 | 0.030 | ≤ 0.02 | **no** | **no** |"),
            std::string::npos)
      << result.markdown;
}

TEST(TrackEval, HandleLateralAndVerticalInTheDoorFrameAndTheMeanOverTheLastFrames) {
  TempDir dir;
  const auto gt = two_door_scene(5).write(dir.path() / "gt");
  // Handle lateral errors 5, 4, 3, 2, 1 cm (along the width: -y here), vertical 1 cm up.
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 5; ++f) {
    const Vector3d error = (0.05 - 0.01 * f) * kLateral + Vector3d(0, 0, 0.01);
    lines.push_back(tracked_line(f, door(kDoor, kFacing, 0.9, 2.0, handle(kHandle + error))));
  }
  EvalOptions options;
  options.metrics = {"tracking"};
  options.track_last_frames = 2;
  const auto result = evaluate(gt.string(), write_results(dir.path(), lines).string(), options);
  const auto& t = result.json["tracking"];
  EXPECT_NEAR(num(t["final"]["handle_lateral_m"]), 0.01, 1e-12);
  EXPECT_NEAR(num(t["final"]["handle_vertical_m"]), 0.01, 1e-12);
  EXPECT_NEAR(num(t["final"]["handle_normal_m"]), 0.0, 1e-12);
  EXPECT_EQ(t["handle_recent_abs"]["frames"], 2);
  EXPECT_NEAR(num(t["handle_recent_abs"]["lateral_m"]), 0.015, 1e-12);  // (2 + 1) / 2 cm
  EXPECT_NEAR(num(t["summary_abs"]["handle_lateral_m"]["mean"]), 0.03, 1e-12);
  EXPECT_NEAR(num(t["summary_abs"]["handle_lateral_m"]["max"]), 0.05, 1e-12);
  // Without the `track` extension (any door detector) the metric works and says so.
  EXPECT_EQ(t["frames_with_track"], 0);
  bool warned = false;
  for (const auto& w : result.warnings)
    warned |= w.find("no `track` extension") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(TrackEval, EstimateAtTheInterferingDoorIsATargetSwitch) {
  TempDir dir;
  const auto gt = two_door_scene(4).write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 4; ++f)
    lines.push_back(tracked_line(f, door(f == 2 ? kOther : kDoor, kFacing, 0.9, 2.0)));
  const auto pred = write_results(dir.path(), lines).string();
  EvalOptions options;
  options.metrics = {"tracking"};
  const auto result = evaluate(gt.string(), pred, options);
  EXPECT_EQ(result.json["tracking"]["target"], "door0");
  EXPECT_EQ(result.json["tracking"]["target_switches"], 1);
  EXPECT_EQ(result.json["tracking"]["per_frame"][2]["nearest"], "door1");
  EXPECT_TRUE(result.json["tracking"]["per_frame"][2]["switch"].get<bool>());
  EXPECT_NE(result.markdown.find("frames 2 (door1)"), std::string::npos) << result.markdown;
  // Targeting door1 explicitly makes the three frames at door0 the switches.
  options.track_target = "door1";
  const auto other = evaluate(gt.string(), pred, options);
  EXPECT_EQ(other.json["tracking"]["target_switches"], 3);
  EXPECT_NEAR(num(other.json["tracking"]["final"]["center_m"]), 1.5, 1e-12);
  options.track_target = "door9";
  try {
    evaluate(gt.string(), pred, options);
    FAIL() << "an unknown target must be rejected";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("'door9' is not a door"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("doors: door0, door1"), std::string::npos) << e.what();
  }
}

TEST(TrackEval, MalformedTrackFieldsGiveWarningsNotErrors) {
  TempDir dir;
  const auto gt = two_door_scene(4).write(dir.path() / "gt");
  std::vector<nlohmann::json> lines;
  for (int f = 0; f < 4; ++f) {
    auto d = door(kDoor, kFacing, 0.9, 2.0, handle(kHandle));
    d["track"] = track("updated", 0.7, f + 1);
    lines.push_back(tracked_line(f, d));
  }
  lines[0]["doors"][0]["track"]["iou"] = "NaN";  // a string, as some writers spell NaN
  lines[1]["doors"][0]["track"]["iou"] = 1.5;    // outside 0..1
  lines[2]["doors"][0]["track"]["status"] = "tracking";
  lines[2]["doors"][0]["track"]["measurements"] = -3;
  lines[3]["doors"][0]["track"] = 7;
  const auto pred = write_results(dir.path(), lines).string();
  EvalOptions options;
  options.metrics = {"tracking"};
  const auto result = evaluate(gt.string(), pred, options);
  auto warned = [&](const std::string& text) {
    for (const auto& w : result.warnings)
      if (w.find(text) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(warned(pred + ":1: doors[0].track.iou: must be a number within 0..1 or null; "
                            "ignored (and 1 more lines)"));
  EXPECT_TRUE(warned(pred + ":3: doors[0].track.status: 'tracking' is not init"));
  EXPECT_TRUE(warned(pred + ":3: doors[0].track.measurements: must be an integer >= 0"));
  EXPECT_TRUE(warned(pred + ":4: doors[0].track: must be an object, not number"));
  const auto& t = result.json["tracking"];
  EXPECT_EQ(t["iou_frames"], 1);  // only line 3 has a valid IoU
  EXPECT_EQ(t["statuses"]["updated"], 2);
  EXPECT_NEAR(num(t["final"]["handle_3d_m"]), 0.0, 1e-12);
  // The results format guarantees finite door numbers: a null width (NaN written by a JSON
  // library) is a clear error naming the line, not a crash.
  lines[1]["doors"][0]["width"] = nullptr;
  const auto bad = write_results(dir.path(), lines, "bad.jsonl").string();
  try {
    evaluate(gt.string(), bad, options);
    FAIL() << "a null width must be rejected";
  } catch (const EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.jsonl:2: doors[0].width"), std::string::npos)
        << e.what();
  }
}

TEST(TrackEval, LabelledRunsGiveTheStrategiesTable) {
  TempDir dir;
  const auto gt = two_door_scene(3).write(dir.path() / "gt");
  std::vector<EvalRun> runs;
  const std::vector<std::pair<std::string, double>> strategies = {{"conservative", 0.8},
                                                                  {"dummy", -1}};
  for (const auto& [name, iou] : strategies) {
    std::vector<nlohmann::json> lines;
    for (int f = 0; f < 3; ++f) {
      auto d = door(kDoor, kFacing, name == "dummy" ? 0.95 : 0.91, 2.0, handle(kHandle));
      d["track"] = track(f == 0 ? "init" : "updated",
                         iou < 0 ? nlohmann::json(nullptr) : nlohmann::json(iou), f + 1);
      d["track"]["strategy"] = name;
      lines.push_back(tracked_line(f, d));
    }
    runs.push_back({gt.string(), write_results(dir.path(), lines, name + ".jsonl").string(), name});
  }
  const auto result = evaluate(runs, EvalOptions{});
  const auto& rows = result.json["tracking_comparison"];
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["label"], "conservative");
  EXPECT_NEAR(num(rows[0]["mean_iou"]), 0.8, 1e-12);
  EXPECT_EQ(rows[0]["frames_updated"], 3);
  EXPECT_EQ(rows[0]["measurements"], 3);
  EXPECT_NEAR(num(rows[0]["final"]["width_m"]), 0.01, 1e-12);
  EXPECT_TRUE(rows[1]["mean_iou"].is_null());
  EXPECT_NEAR(num(rows[1]["final"]["width_m"]), 0.05, 1e-12);
  EXPECT_NE(result.markdown.find("## Re-projection strategies"), std::string::npos);
  EXPECT_NE(result.markdown.find("| dummy | dummy | door0 | 3 | 3 | 3 | – | 0 | 0.050 |"),
            std::string::npos)
      << result.markdown;
  EXPECT_NE(result.markdown.find("## Tracking (Kalman thesis, sections 3.5.2, 3.5.3, 3.7) — dummy"),
            std::string::npos);
  runs[1].label = "conservative";
  EXPECT_THROW(evaluate(runs, EvalOptions{}), EvalError);  // a label twice
}

struct Cli {
  int code = -1;
  std::string out, err;
};

Cli lintel_cli(const TempDir& dir, const std::string& args) {
  const auto out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command =
      std::string(LINTEL_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

TEST(TrackEval, CliScoresOneRunAndComparesLabelledRuns) {
  TempDir dir;
  const auto gt = two_door_scene(12).write(dir.path() / "gt");
  std::vector<std::string> files;
  for (const std::string name : {"bold", "aggressive"}) {
    std::vector<nlohmann::json> lines;
    for (int f = 0; f < 12; ++f) {
      // Width converging from 10 cm too wide to exact; the aggressive run jumps to door1 once.
      auto d = door(name == "aggressive" && f == 6 ? kOther : kDoor, kFacing,
                    0.9 + 0.01 * (10 - std::min(f, 10)), 2.0, handle(kHandle));
      d["track"] = track("updated", 0.6, f + 1);
      d["track"]["strategy"] = name;
      lines.push_back(tracked_line(f, d));
    }
    files.push_back(write_results(dir.path(), lines, name + ".jsonl").string());
  }
  const auto one = lintel_cli(dir, "eval --gt " + gt.string() + " --pred " + files[0] +
                                       " --metrics tracking --last-frames 3 --report " +
                                       (dir.path() / "report").string());
  ASSERT_EQ(one.code, 0) << one.err;
  EXPECT_NE(one.out.find("## Tracking (Kalman thesis"), std::string::npos) << one.out;
  // Convergence rows at the 1st, 5th, 10th and last (12th) frame with a target.
  EXPECT_NE(one.out.find("| 1 | 0 | updated | 1 | 0.100 |"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("| 5 | 4 | updated | 5 | 0.060 |"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("| 10 | 9 | updated | 10 | 0.010 |"), std::string::npos) << one.out;
  EXPECT_NE(one.out.find("| 12 | 11 | updated | 12 | 0.000 |"), std::string::npos) << one.out;
  const auto report = nlohmann::json::parse(read_text(dir.path() / "report" / "report.json"));
  EXPECT_EQ(report["tracking"]["last_frames"], 3);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "report" / "tracking_errors_vs_frame.svg"));

  const auto both = lintel_cli(dir, "eval --gt " + gt.string() + " --pred b=" + files[0] +
                                        " --pred " + files[1] + " --metrics tracking");
  ASSERT_EQ(both.code, 0) << both.err;
  EXPECT_NE(both.out.find("| b | bold | door0 | 12 | 12 | 12 | 0.600 | 0 |"), std::string::npos)
      << both.out;
  EXPECT_NE(both.out.find("| aggressive | aggressive | door0 | 12 | 12 | 12 | 0.600 | 1 |"),
            std::string::npos)
      << both.out;

  const auto missing = lintel_cli(dir, "eval --gt " + gt.string() + " --pred " + files[0] +
                                           " --metrics tracking --target nope");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("tracking target 'nope' is not a door"), std::string::npos)
      << missing.err;
}

}  // namespace
}  // namespace lintel::testing
