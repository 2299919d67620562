// 2D box precision / recall / F1 at IoU 0.5 on hand-made labels and on real DoorDetect images.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "groundtruth/box_eval.hpp"
#include "groundtruth/convert.hpp"
#include "groundtruth/eval.hpp"
#include "tests/groundtruth/gt_test_support.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {
namespace {

namespace fs = std::filesystem;
using groundtruth::evaluate;

nlohmann::json box(const std::string& cls, double x0, double y0, double x1, double y1,
                   double score = 0.9) {
  return {{"class", cls}, {"xyxy", {x0, y0, x1, y1}}, {"score", score}};
}

// A 200 x 100 image whose one door fills its left half: pixels [0, 0, 100, 100].
fs::path one_image_folder(const fs::path& folder) {
  fs::create_directories(folder);
  cv::imwrite((folder / "a.png").string(), cv::Mat(100, 200, CV_8UC3, cv::Scalar(80, 80, 80)));
  std::ofstream(folder / "a.txt") << "0 0.25 0.5 0.5 1.0\n";
  std::ofstream(folder / "classes.txt") << "door\nhandle\n";
  return folder;
}

double f1_of(const nlohmann::json& boxes, const std::string& cls) {
  for (const auto& row : boxes["classes"])
    if (row["class"] == cls) return row["f1"].is_null() ? -1 : row["f1"].get<double>();
  return -2;
}

TEST(BoxEval, IouOfExactlyOneHalfMatchesJustBelowDoesNot) {
  EXPECT_DOUBLE_EQ(iou(Box{"", 0, 0, 100, 100, 0}, Box{"", 0, 0, 100, 50, 0}), 0.5);
  TempDir dir;
  const auto images = one_image_folder(dir.path() / "images");
  auto half = result_line(0, "a.png");
  half["boxes"].push_back(box("door", 0, 0, 100, 50));
  auto result = evaluate(images.string(), write_results(dir.path(), {half}).string(), {});
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["recall"].get<double>(), 1.0);

  auto below = result_line(0, "a.png");
  below["boxes"].push_back(box("door", 0, 0, 100, 49.9));
  result =
      evaluate(images.string(), write_results(dir.path(), {below}, "below.jsonl").string(), {});
  EXPECT_EQ(result.json["boxes"]["all"]["true_positives"], 0);
  EXPECT_EQ(result.json["boxes"]["all"]["false_positives"], 1);
  EXPECT_EQ(result.json["boxes"]["all"]["false_negatives"], 1);
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["f1"].get<double>(), 0.0);
}

// Hand-worked rankings: hit, miss, hit over 2 truths -> recall 0.5 at precision 1, recall 1 at
// precision 2/3 -> AP = 0.5 * 1 + 0.5 * 2/3. Misses after the last hit change nothing; a truth
// never found caps AP at the recall reached; a miss ranked first lowers every later precision.
TEST(BoxEval, AveragePrecisionIsTheAreaUnderTheMonotonePrecisionRecallCurve) {
  using groundtruth::average_precision;
  EXPECT_NEAR(average_precision({true, false, true}, 2), 0.5 + 0.5 * 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(average_precision({true, false, true, false, false}, 2), 0.5 + 0.5 * 2.0 / 3.0,
              1e-12);
  EXPECT_NEAR(average_precision({true}, 4), 0.25, 1e-12);
  EXPECT_NEAR(average_precision({false, true}, 1), 0.5, 1e-12);
  // A later, higher precision lifts the earlier recall step (interpolation): miss, hit, hit, hit
  // over 3 truths -> each third of recall at precision max(1/2, 2/3, 3/4) = 3/4.
  EXPECT_NEAR(average_precision({false, true, true, true}, 3), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(average_precision({}, 3), 0.0);
  EXPECT_TRUE(std::isnan(average_precision({true}, 0)));
}

// Low-scoring boxes count for AP only when a minimum score is given: one true door at 0.9 and
// one false door at 0.1; with min score 0.5 precision is 1 and the false box is not counted,
// while AP (hit first) is 1 either way.
TEST(BoxEval, MinimumScoreLimitsTheCountsButNotAveragePrecision) {
  TempDir dir;
  const auto images = one_image_folder(dir.path() / "images");
  auto line = result_line(0, "a.png");
  line["boxes"].push_back(box("door", 0, 0, 100, 100, 0.9));
  line["boxes"].push_back(box("door", 120, 0, 200, 100, 0.1));
  const auto results = write_results(dir.path(), {line}).string();
  auto all = evaluate(images.string(), results, {});
  EXPECT_DOUBLE_EQ(all.json["boxes"]["all"]["precision"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(all.json["boxes"]["classes"][0]["average_precision"].get<double>(), 1.0);
  groundtruth::EvalOptions options;
  options.box_min_score = 0.5;
  auto strict = evaluate(images.string(), results, options);
  EXPECT_DOUBLE_EQ(strict.json["boxes"]["all"]["precision"].get<double>(), 1.0);
  EXPECT_EQ(strict.json["boxes"]["all"]["false_positives"], 0);
  EXPECT_DOUBLE_EQ(strict.json["boxes"]["classes"][0]["average_precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(strict.json["boxes"]["all"]["average_precision"].get<double>(), 1.0);
}

TEST(BoxEval, GreedyByScoreAndClassesKeptApart) {
  TempDir dir;
  const auto images = one_image_folder(dir.path() / "images");
  auto line = result_line(0, "a.png");
  line["boxes"].push_back(box("door", 0, 0, 100, 60, 0.4));     // IoU 0.6, lower score: duplicate
  line["boxes"].push_back(box("door", 0, 0, 100, 95, 0.8));     // IoU 0.95, taken first
  line["boxes"].push_back(box("handle", 0, 0, 100, 100, 0.9));  // right place, wrong class
  const auto result = evaluate(images.string(), write_results(dir.path(), {line}).string(), {});
  const auto& rows = result.json["boxes"]["classes"];
  EXPECT_EQ(rows[0]["class"], "door");
  EXPECT_EQ(rows[0]["true_positives"], 1);
  EXPECT_EQ(rows[0]["false_positives"], 1);
  EXPECT_DOUBLE_EQ(rows[0]["precision"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(rows[0]["recall"].get<double>(), 1.0);
  EXPECT_NEAR(rows[0]["f1"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_EQ(rows[1]["class"], "handle");
  EXPECT_EQ(rows[1]["false_positives"], 1);
  EXPECT_TRUE(rows[1]["recall"].is_null());  // no handle in the ground truth
}

TEST(BoxEval, UnknownSourceIsAnErrorNamingTheLine) {
  TempDir dir;
  const auto images = one_image_folder(dir.path() / "images");
  const auto pred = write_results(dir.path(), {result_line(0, "a.png"), result_line(1, "b.png")});
  try {
    evaluate(images.string(), pred.string(), {});
    FAIL() << "expected EvalError";
  } catch (const groundtruth::EvalError& e) {
    EXPECT_NE(std::string(e.what()).find("results.jsonl:2: source 'b.png' is not an image"),
              std::string::npos)
        << e.what();
  }
}

// Real check on DoorDetect images: predictions made from the labels themselves score 1,
// the same boxes shifted right by half their width (IoU 1/3) score 0.
class DoorDetectDev : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = shared_data() / "doordetect-dev";
    if (!fs::is_directory(root_ / "images")) GTEST_SKIP() << "no " << root_;
    for (const char* stem : {"000c9e454bbf6d0d", "00bfeaa4a297dd65", "00cb40d7ea24aa3b",
                             "00d3fcbc86861f4a", "00d8dd6d2ce6fc70"})
      stems_.push_back(stem);
    names_ = {"door", "handle", "cabinet door", "refrigerator door"};
  }
  std::vector<nlohmann::json> lines(double shift_in_widths) const {
    std::vector<nlohmann::json> out;
    for (std::size_t i = 0; i < stems_.size(); ++i) {
      const fs::path image = root_ / "images" / (stems_[i] + ".jpg");
      const cv::Mat mat = cv::imread(image.string());
      auto line = result_line(static_cast<int>(i), "images/" + stems_[i] + ".jpg");
      std::ifstream labels(root_ / "labels" / (stems_[i] + ".txt"));
      int cls = 0;
      double cx = 0, cy = 0, w = 0, h = 0;
      while (labels >> cls >> cx >> cy >> w >> h) {
        const double x0 = (cx - w / 2 + shift_in_widths * w) * mat.cols, x1 = x0 + w * mat.cols;
        line["boxes"].push_back(
            box(names_[cls], x0, (cy - h / 2) * mat.rows, x1, (cy + h / 2) * mat.rows));
      }
      out.push_back(line);
    }
    return out;
  }
  fs::path root_;
  std::vector<std::string> stems_, names_;
};

TEST_F(DoorDetectDev, LabelsAsPredictionsScoreOneShiftedByHalfABoxScoreZero) {
  TempDir dir;
  auto result = evaluate(root_.string(), write_results(dir.path(), lines(0)).string(), {});
  const auto& all = result.json["boxes"]["all"];
  EXPECT_GT(all["truths"].get<int>(), 5);
  EXPECT_DOUBLE_EQ(all["precision"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(all["recall"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(all["f1"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(f1_of(result.json["boxes"], "door"), 1.0);
  EXPECT_EQ(result.json["boxes"]["images"], 5);
  ASSERT_EQ(result.warnings.size(), 1u);  // the other 115 images are not scored
  EXPECT_NE(result.warnings[0].find("115 of 120 labelled images"), std::string::npos);

  result =
      evaluate(root_.string(), write_results(dir.path(), lines(0.5), "shifted.jsonl").string(), {});
  EXPECT_EQ(result.json["boxes"]["all"]["true_positives"], 0);
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["precision"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["recall"].get<double>(), 0.0);
}

TEST_F(DoorDetectDev, ImagesFolderAndBareFileNamesWork) {
  TempDir dir;
  auto in_lines = lines(0);
  for (auto& line : in_lines)
    line["source"] = fs::path(line["source"].get<std::string>()).filename().string();
  const auto result =
      evaluate((root_ / "images").string(), write_results(dir.path(), in_lines).string(), {});
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["f1"].get<double>(), 1.0);
}

TEST_F(DoorDetectDev, ConvertedDatasetScoresTheSame) {
  TempDir dir;
  const fs::path images = dir.path() / "in" / "images";
  fs::create_directories(images);
  fs::create_directories(dir.path() / "in" / "labels");
  for (const auto& stem : stems_) {
    fs::copy_file(root_ / "images" / (stem + ".jpg"), images / (stem + ".jpg"));
    fs::copy_file(root_ / "labels" / (stem + ".txt"),
                  dir.path() / "in" / "labels" / (stem + ".txt"));
  }
  fs::copy_file(root_ / "classes.txt", dir.path() / "in" / "classes.txt");
  const fs::path out = dir.path() / "dataset";
  ASSERT_EQ(groundtruth::convert_image_folder((dir.path() / "in").string(), out.string(), ""), 5);
  auto in_lines = lines(0);
  for (std::size_t i = 0; i < in_lines.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "color/%06zu.jpg", i);
    in_lines[i]["source"] = name;
  }
  const auto result = evaluate(out.string(), write_results(dir.path(), in_lines).string(), {});
  EXPECT_DOUBLE_EQ(result.json["boxes"]["all"]["f1"].get<double>(), 1.0);
  EXPECT_TRUE(result.warnings.empty());
}

}  // namespace
}  // namespace lintel::testing
