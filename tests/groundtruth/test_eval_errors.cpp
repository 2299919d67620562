// Bad inputs to `lintel eval`: every error names the file, and the line for JSONL / JSON.
#include <gtest/gtest.h>

#include <fstream>

#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

fs::path small_gt(const TempDir& dir) {
  GtScene scene;
  scene.add_doorway("doorway0", Vector3d(3, 0, 0), Vector3d(1, 0, 0), 0.9);
  for (int f = 0; f < 3; ++f) scene.add_frame(f, Vector3d::Zero(), 0, {{"doorway0", 1.0}});
  return scene.write(dir.path() / "gt");
}

std::string error_of(const fs::path& gt, const fs::path& pred) {
  try {
    groundtruth::evaluate(gt.string(), pred.string(), {});
  } catch (const groundtruth::EvalError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(EvalErrors, MalformedJsonLineNamesTheLine) {
  TempDir dir;
  const auto gt = small_gt(dir);
  const auto pred = dir.write("pred.jsonl", result_line(0).dump() + "\n" + result_line(1).dump() +
                                                "\n{\"frame\": 2, \"doors\": [\n");
  const std::string message = error_of(gt, pred);
  EXPECT_NE(message.find("pred.jsonl:3: not valid JSON"), std::string::npos) << message;
}

TEST(EvalErrors, MissingArrayAndBadNumbersNameLineAndField) {
  TempDir dir;
  const auto gt = small_gt(dir);
  auto line = result_line(0);
  line.erase("handles");
  std::string message = error_of(gt, write_results(dir.path(), {line}));
  EXPECT_NE(message.find("results.jsonl:1: is missing 'handles'"), std::string::npos) << message;

  line = result_line(0);
  line["doorways"].push_back({{"center", {1, 2}}, {"normal", {1, 0, 0}}, {"width", 0.9}});
  message = error_of(gt, write_results(dir.path(), {result_line(1), line}));
  EXPECT_NE(message.find("results.jsonl:2: doorways[0].center: must be an array of 3 numbers"),
            std::string::npos)
      << message;
}

TEST(EvalErrors, WrongGroundTruthVersionOrFormatIsRejected) {
  TempDir dir;
  const auto gt = small_gt(dir);
  auto json = nlohmann::json::parse(read_text(gt / "groundtruth.json"));
  json["version"] = 2;
  std::ofstream(gt / "groundtruth.json") << json.dump();
  const auto pred = write_results(dir.path(), {result_line(0)});
  std::string message = error_of(gt, pred);
  EXPECT_NE(message.find("groundtruth.json: version: is 2; this lintel reads version 1 only"),
            std::string::npos)
      << message;
  json["version"] = 1;
  json["format"] = "lintel-dataset";
  std::ofstream(gt / "groundtruth.json") << json.dump();
  message = error_of(gt, pred);
  EXPECT_NE(message.find("format: is 'lintel-dataset', expected 'lintel-groundtruth'"),
            std::string::npos)
      << message;
}

TEST(EvalErrors, GroundTruthSyntaxErrorNamesLineAndColumn) {
  TempDir dir;
  const auto gt = small_gt(dir);
  std::ofstream(gt / "groundtruth.json")
      << "{\n  \"format\": \"lintel-groundtruth\",\n  \"version\": 1,,\n}";
  const std::string message = error_of(gt, write_results(dir.path(), {result_line(0)}));
  EXPECT_NE(message.find("groundtruth.json:3:"), std::string::npos) << message;
}

TEST(EvalErrors, WrongResultsVersionIsRejected) {
  TempDir dir;
  const auto gt = small_gt(dir);
  auto line = result_line(0);
  line["version"] = 2;
  const std::string message = error_of(gt, write_results(dir.path(), {line}));
  EXPECT_NE(message.find("results.jsonl:1: version: is 2"), std::string::npos) << message;
}

TEST(EvalErrors, FramesAndSourcesNotInTheGroundTruth) {
  TempDir dir;
  const auto gt = small_gt(dir);
  std::string message = error_of(gt, write_results(dir.path(), {result_line(0), result_line(7)}));
  EXPECT_NE(message.find("results.jsonl:2: frame 7 is not in the ground truth"), std::string::npos)
      << message;
  EXPECT_NE(message.find("frames 0 to 2"), std::string::npos) << message;

  message = error_of(gt, write_results(dir.path(), {result_line(0, "cloud/000001.pcd")}));
  EXPECT_NE(message.find("results.jsonl:1: source 'cloud/000001.pcd' is not a file of frame 0"),
            std::string::npos)
      << message;
  // The file name alone is accepted (results of a run on the cloud/ folder).
  EXPECT_EQ(error_of(gt, write_results(dir.path(), {result_line(0, "000000.pcd")})), "(no error)");

  message = error_of(gt, write_results(dir.path(), {result_line(1), result_line(1)}));
  EXPECT_NE(message.find("results.jsonl:2: frame 1 was already given on line 1"), std::string::npos)
      << message;
}

TEST(EvalErrors, MissingFilesAreNamed) {
  TempDir dir;
  const auto gt = small_gt(dir);
  std::string message = error_of(gt, dir.path() / "nope.jsonl");
  EXPECT_NE(message.find("nope.jsonl: cannot open the results file"), std::string::npos) << message;
  dir.write("run.jsonl.partial", "");
  message = error_of(gt, dir.path() / "run.jsonl");
  EXPECT_NE(message.find("a .partial file exists"), std::string::npos) << message;
  message = error_of(dir.path() / "no-gt", write_results(dir.path(), {result_line(0)}));
  EXPECT_NE(message.find("no-gt: no such ground-truth file or folder"), std::string::npos)
      << message;
  fs::create_directories(dir.path() / "empty");
  message = error_of(dir.path() / "empty", write_results(dir.path(), {result_line(0)}));
  EXPECT_NE(message.find("holds no image files"), std::string::npos) << message;
}

TEST(EvalErrors, BadYoloLabelNamesFileAndLine) {
  TempDir dir;
  dir.write("imgs/classes.txt", "door\n");
  dir.write("imgs/a.txt", "0 0.5 0.5 0.2 0.2\n0 0.5 1.7 0.2 0.2\n");
  dir.write("imgs/a.png", "not really a png");
  const std::string message =
      error_of(dir.path() / "imgs", write_results(dir.path(), {result_line(0, "a.png")}));
  EXPECT_NE(message.find("a.txt:2: '1.7' is not a number in 0..1"), std::string::npos) << message;
}

TEST(EvalErrors, BadOptionsAreRejected) {
  TempDir dir;
  const auto gt = small_gt(dir);
  groundtruth::EvalOptions options;
  options.iou_threshold = 0;
  EXPECT_THROW(groundtruth::evaluate(gt.string(),
                                     write_results(dir.path(), {result_line(0)}).string(), options),
               groundtruth::EvalError);
}

}  // namespace
}  // namespace lintel::testing
