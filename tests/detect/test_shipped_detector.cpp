// The shipped detector (models/doors_lintel.onnx, docs/model_card.md) through
// pipelines/image_doors_learned.yaml and the lintel program, on three DoorDetect dev photos: its
// boxes must stay those recorded in tests/detect/shipped_detector_expected.json (written by
// tests/detect/record_shipped_detector.sh when the model is retrained). Tolerances: the same
// weights through the same OpenCV DNN differ only by float summation order (thread count, CPU
// kernels): 2e-4 in scores and boxes between PyTorch and OpenCV (learn/export.py's check), so
// IoU >= 0.95 and |score difference| <= 0.02 hold with room; boxes within 0.03 of the threshold
// may come or go, so only boxes scoring >= their class's threshold + 0.03 are required on
// either side.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "nodes/common/results.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::detect {
namespace {

namespace fs = std::filesystem;

Boxes boxes_of(const nlohmann::json& list) {
  Boxes out;
  for (const auto& b : list)
    out.push_back({b.at("class").get<std::string>(), b["xyxy"][0].get<double>(),
                   b["xyxy"][1].get<double>(), b["xyxy"][2].get<double>(),
                   b["xyxy"][3].get<double>(), b.at("score").get<double>()});
  return out;
}

// Every box of `required` scoring >= its class's threshold + 0.03 has a box of its class in
// `found` at IoU >= 0.95 and a score within 0.02; returns what is missing.
std::string unmatched(const Boxes& required, const Boxes& found, const nlohmann::json& thresholds,
                      const std::string& side) {
  std::string text;
  for (const Box& r : required) {
    if (r.score < thresholds.at(r.class_name).get<double>() + 0.03) continue;
    bool ok = false;
    for (const Box& f : found)
      if (f.class_name == r.class_name && iou(r, f) >= 0.95 && std::abs(f.score - r.score) <= 0.02)
        ok = true;
    if (!ok) {
      std::ostringstream line;
      line << side << " " << r.class_name << " [" << r.x0 << " " << r.y0 << " " << r.x1 << " "
           << r.y1 << "] " << r.score << "; ";
      text += line.str();
    }
  }
  return text;
}

TEST(ShippedDetector, BoxesOnThreeDevPhotosStayAsRecorded) {
  const fs::path source = LINTEL_SOURCE_DIR;
  const fs::path dev = source.parent_path() / "shared/data/doordetect-dev/images";
  if (!fs::is_directory(dev)) GTEST_SKIP() << "no " << dev;
  ASSERT_TRUE(fs::is_regular_file(source / "models/doors_lintel.onnx"))
      << "the shipped model is missing";
  std::ifstream in(source / "tests/detect/shipped_detector_expected.json");
  ASSERT_TRUE(in) << "tests/detect/shipped_detector_expected.json is missing";
  const auto expected = nlohmann::json::parse(in);
  const nlohmann::json& thresholds = expected.at("class_thresholds");
  lintel::testing::TempDir dir;
  const auto photos = dir.path() / "photos";
  fs::create_directories(photos);
  for (const auto& [name, _] : expected.at("photos").items())
    fs::copy_file(dev / name, photos / name);
  const auto results = dir.path() / "r.jsonl";
  // Run from another folder: the pipeline finds its model through ${pipeline_dir}.
  std::ostringstream command_text;
  command_text << "cd " << dir.path().string() << " && " << LINTEL_BINARY << " run "
               << (source / "pipelines/image_doors_learned.yaml").string()
               << " --threads 1 --input " << photos.string() << " --output " << results.string()
               << " > log.txt 2>&1";
  const std::string command = command_text.str();
  ASSERT_EQ(std::system(command.c_str()), 0) << lintel::testing::read_text(dir.path() / "log.txt");
  const auto lines = lintel::testing::read_lines(results);
  ASSERT_EQ(lines.size(), expected["photos"].size());
  int required = 0;
  for (const std::string& line : lines) {
    const auto json = nlohmann::json::parse(line);
    const std::string name = json.at("source").get<std::string>();
    ASSERT_TRUE(expected["photos"].contains(name)) << name;
    const auto want = boxes_of(expected["photos"][name]);
    const auto got = boxes_of(json.at("boxes"));
    for (const Box& b : got) EXPECT_GE(b.score, thresholds.at(b.class_name).get<double>()) << name;
    for (const Box& w : want)
      required += w.score >= thresholds.at(w.class_name).get<double>() + 0.03;
    EXPECT_EQ(unmatched(want, got, thresholds, "expected, not found:") +
                  unmatched(got, want, thresholds, "found, not expected:"),
              "")
        << name;
  }
  // The three photos were picked to hold a door and a handle the model finds.
  EXPECT_GE(required, 3);
}

}  // namespace
}  // namespace lintel::detect
