// The detect nodes in a pipeline run by the lintel program: a folder of photos, recorded YOLO
// box files beside them and a YOLOv8 ONNX model; one results line per photo, `source` naming it,
// the boxes of both sources in that photo's pixels.
#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "onnx_fixtures.hpp"
#include "tests/helpers.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::detect {
namespace {

TEST(DetectPipeline, BoxFilesAndOnnxModelThroughLintelRun) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto photos = dir.path() / "photos";
  std::filesystem::create_directories(photos);
  ASSERT_TRUE(
      cv::imwrite((photos / "a.png").string(), cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(60))));
  ASSERT_TRUE(
      cv::imwrite((photos / "b.png").string(), cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(60))));
  dir.write("labels/a.txt", "0 0.5 0.5 0.25 0.5 0.8\n");
  dir.write("labels/b.txt", "1 0.5 0.5 0.1 0.1\n");
  // One v8 door at net (160, 160) size 64 x 64 in a 320 x 320 input, 30 empty anchors.
  nlohmann::json data = nlohmann::json::array();
  for (int row = 0; row < 6; ++row)
    for (int a = 0; a < 30; ++a) {
      const double first[6] = {160, 160, 64, 64, 0.9, 0.0};
      data.push_back(a == 0 ? first[row] : 0.0);
    }
  const auto model = dir.path() / "v8.onnx";
  ASSERT_EQ(testing::make_model("constant", model, 320, 320,
                                nlohmann::json{{"shape", {1, 6, 30}}, {"data", data}}.dump()),
            "");
  const auto pipeline = dir.write(
      "detect.yaml", testing::cat(R"(version: 1
name: detect_test
source:
  id: input
  type: io.image_source
nodes:
  - id: recorded
    type: detect.box_file
    params: {path: )",
                                  lintel::testing::quoted(dir.path() / "labels"), R"(}
    inputs: {image: input.image}
  - id: yolo
    type: detect.onnx
    params: {model: )",
                                  lintel::testing::quoted(model), R"(, input_size: [320, 320]}
    inputs: {image: input.image}
  - id: boxes
    type: image.merge_boxes
    inputs: {a: recorded.boxes, b: yolo.boxes}
outputs:
  boxes: boxes.boxes
)"));
  const auto results = dir.path() / "results.jsonl";
  const std::string command = testing::cat(LINTEL_BINARY, " run ", pipeline.string(), " --input ",
                                           photos.string(), " --output ", results.string(), " > ",
                                           (dir.path() / "log.txt").string(), " 2>&1");
  ASSERT_EQ(std::system(command.c_str()), 0) << lintel::testing::read_text(dir.path() / "log.txt");
  const auto lines = lintel::testing::read_lines(results);
  ASSERT_EQ(lines.size(), 2u);
  const auto a = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(a["source"], "a.png");
  // Recorded door [240, 120, 400, 360] score 0.8; the model's door: scale 0.5, 40 rows of
  // padding -> [256, 176, 384, 304] score 0.9.
  ASSERT_EQ(a["boxes"].size(), 2u) << lines[0];
  const auto b = nlohmann::json::parse(lines[1]);
  EXPECT_EQ(b["source"], "b.png");
  ASSERT_EQ(b["boxes"].size(), 2u) << lines[1];
  bool model_box = false, handle_box = false;
  for (const auto& box : b["boxes"]) {
    // 320 x 240 -> scale 1, 40 rows of padding: the model's door at [128, 88, 192, 152].
    if (box["class"] == "door" && std::abs(box["xyxy"][1].get<double>() - 88) < 1e-3)
      model_box = true;
    if (box["class"] == "handle" && std::abs(box["xyxy"][0].get<double>() - 144) < 1e-3)
      handle_box = true;
  }
  EXPECT_TRUE(model_box) << lines[1];
  EXPECT_TRUE(handle_box) << lines[1];
}

}  // namespace
}  // namespace lintel::detect
