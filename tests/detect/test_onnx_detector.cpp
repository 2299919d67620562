// detect.onnx on ONNX models built by the test (tests/detect/make_onnx_models.py) whose output
// is a known constant, in the YOLOv5 and YOLOv8 layouts: after letterbox undo and NMS exactly
// the expected boxes come out.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/detect/yolo_decode.hpp"
#include "onnx_fixtures.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::detect {
namespace {

using nlohmann::json;

// Anchors in network-input pixels of a 320 x 320 input: cx cy w h objectness, door, handle.
struct Anchor {
  double cx, cy, w, h, obj, door, handle;
};
const std::vector<Anchor> kAnchors = {
    {150, 140, 100, 80, 0.9, 0.9, 0.1},  // door, score 0.81 (v5) / 0.9 (v8)
    {155, 142, 100, 80, 0.8, 0.9, 0.1},  // the same door, worse: suppressed by NMS (IoU 0.85)
    {150, 140, 100, 80, 0.9, 0.1, 0.8},  // a handle on the same spot: another class survives
    {250, 200, 40, 40, 0.2, 0.2, 0.0},   // below the 0.25 threshold in both layouts
    {100, 20, 40, 20, 0.9, 0.9, 0.0},    // wholly in the letterbox border (rows 0-40): dropped
    // Empty anchors, so that N (26) exceeds 5 + C and the layout is not ambiguous: with 7
    // anchors, [1, 7, 7] would fit both layouts (real models have thousands of anchors).
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
    {0, 0, 0, 0, 0, 0, 0},
};

std::string v5_spec() {
  json data = json::array();
  for (const Anchor& a : kAnchors)
    for (double v : {a.cx, a.cy, a.w, a.h, a.obj, a.door, a.handle}) data.push_back(v);
  return json{{"shape", {1, kAnchors.size(), 7}}, {"data", data}}.dump();
}

std::string v8_spec() {
  json data = json::array();
  for (int row = 0; row < 6; ++row)
    for (const Anchor& a : kAnchors) {
      const double values[6] = {a.cx, a.cy, a.w, a.h, a.door, a.handle};
      data.push_back(values[row]);
    }
  return json{{"shape", {1, 6, kAnchors.size()}}, {"data", data}}.dump();
}

std::shared_ptr<const Image> grey_image(int width, int height) {
  return std::make_shared<const Image>(Image{cv::Mat(height, width, CV_8UC3, cv::Scalar::all(90))});
}

std::string params(const std::filesystem::path& model, const std::string& more = "") {
  return testing::cat("{model: ", lintel::testing::quoted(model), ", input_size: [320, 320]",
                      more.empty() ? "" : ", ", more, "}");
}

Boxes detect(const std::filesystem::path& model, const std::string& more, int width, int height) {
  graph::NodeHarness node(lintel::testing::node_registry(), "detect.onnx", params(model, more));
  node.feed("image", grey_image(width, height));
  node.run();
  return *node.output<Boxes>("boxes");
}

// A 640 x 480 image letterboxed into 320 x 320: scale 0.5, 40 rows of padding above.
void expect_door_and_handle(const Boxes& boxes, double door_score, double handle_score) {
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].class_name, "door");
  EXPECT_NEAR(boxes[0].score, door_score, 1e-6);
  EXPECT_NEAR(boxes[0].x0, (150 - 50) / 0.5, 1e-3);
  EXPECT_NEAR(boxes[0].x1, (150 + 50) / 0.5, 1e-3);
  EXPECT_NEAR(boxes[0].y0, (140 - 40 - 40) / 0.5, 1e-3);
  EXPECT_NEAR(boxes[0].y1, (140 + 40 - 40) / 0.5, 1e-3);
  EXPECT_EQ(boxes[1].class_name, "handle");
  EXPECT_NEAR(boxes[1].score, handle_score, 1e-6);
  EXPECT_NEAR(boxes[1].x0, 200, 1e-3);
}

TEST(OnnxDetector, YoloV5LayoutLetterboxUndoAndNms) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "v5.onnx";
  ASSERT_EQ(testing::make_model("constant", model, 320, 320, v5_spec()), "");
  expect_door_and_handle(detect(model, "", 640, 480), 0.81, 0.72);
  // Forced layout gives the same; class-agnostic NMS drops the handle under the door.
  expect_door_and_handle(detect(model, "layout: v5", 640, 480), 0.81, 0.72);
  EXPECT_EQ(detect(model, "class_agnostic_nms: true", 640, 480).size(), 1u);
  const Boxes handles = detect(model, "class_filter: handle", 640, 480);
  ASSERT_EQ(handles.size(), 1u);
  EXPECT_EQ(handles[0].class_name, "handle");
  EXPECT_EQ(detect(model, "max_detections: 1", 640, 480).size(), 1u);
  // A looser NMS keeps the second door too.
  EXPECT_EQ(detect(model, "nms_iou: 0.9", 640, 480).size(), 3u);
}

TEST(OnnxDetector, YoloV8LayoutTransposedWithoutObjectness) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "v8.onnx";
  ASSERT_EQ(testing::make_model("constant", model, 320, 320, v8_spec()), "");
  expect_door_and_handle(detect(model, "", 640, 480), 0.9, 0.8);
}

TEST(OnnxDetector, TallImageLetterboxPadsTheSides) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto model = dir.path() / "v8.onnx";
  ASSERT_EQ(testing::make_model("constant", model, 320, 320, v8_spec()), "");
  // 240 x 480 -> scale 320 / 480, 240 * 2/3 = 160 columns, 80 columns of padding on the left.
  const Boxes boxes = detect(model, "", 240, 480);
  ASSERT_GE(boxes.size(), 1u);
  const double s = 320.0 / 480.0;
  EXPECT_NEAR(boxes[0].x0, (100 - 80) / s, 1e-3);
  EXPECT_NEAR(boxes[0].x1, std::min(240.0, (200 - 80) / s), 1e-3);
  EXPECT_NEAR(boxes[0].y0, 100 / s, 1e-3);
  EXPECT_NEAR(boxes[0].y1, 180 / s, 1e-3);
}

std::string construction_error(const std::string& params_yaml) {
  try {
    graph::NodeHarness node(lintel::testing::node_registry(), "detect.onnx", params_yaml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OnnxDetector, LoadErrorsNameTheFile) {
  LINTEL_REQUIRE_ONNX_WRITER();
  lintel::testing::TempDir dir;
  const auto missing = dir.path() / "missing.onnx";
  EXPECT_NE(construction_error(params(missing)).find(missing.string() + "' does not exist"),
            std::string::npos);
  const auto garbage = dir.path() / "garbage.onnx";
  ASSERT_EQ(testing::make_model("garbage", garbage, 0, 0, ""), "");
  EXPECT_NE(construction_error(params(garbage)).find(garbage.string() + "' is not an ONNX model"),
            std::string::npos)
      << construction_error(params(garbage));
  // Output [1, 10] fits no layout; [1, 6, 9] is v8 with 2 classes, but 3 names are given.
  const auto flat = dir.path() / "flat.onnx";
  ASSERT_EQ(
      testing::make_model("constant", flat, 320, 320, R"({"shape": [1, 2, 3, 4], "fill": 0})"), "");
  EXPECT_NE(construction_error(params(flat)).find("output shape [1, 2, 3, 4] fits neither"),
            std::string::npos)
      << construction_error(params(flat));
  const auto v8 = dir.path() / "v8.onnx";
  ASSERT_EQ(testing::make_model("constant", v8, 320, 320, v8_spec()), "");
  EXPECT_NE(construction_error(params(v8, "classes: 'door,handle,cabinet'")).find("fits neither"),
            std::string::npos);
  EXPECT_NE(construction_error(params(v8, "layout: v5, classes: 'a,b,c,d,e,f,g,h,i,j,k'"))
                .find("classes as YOLOv5"),
            std::string::npos)
      << construction_error(params(v8, "layout: v5, classes: 'a,b,c,d,e,f,g,h,i,j,k'"));
  // The model was exported for 320 x 320: another input size does not run (or mismatches).
  EXPECT_NE(construction_error(
                testing::cat("{model: ", lintel::testing::quoted(v8), ", input_size: [320, 300]}"))
                .find("multiples of stride"),
            std::string::npos);
}

TEST(YoloDecode, LayoutFromShapeAndClassCount) {
  // Both fit [1, 6, 7] with 2 classes: the longer axis is taken as the anchors.
  EXPECT_EQ(detect_layout({1, 6, 7}, 2), YoloLayout::V8);
  EXPECT_EQ(detect_layout({1, 26, 7}, 2), YoloLayout::V5);
  EXPECT_EQ(detect_layout({1, 25200, 85}, 80), YoloLayout::V5);
  EXPECT_EQ(detect_layout({1, 84, 8400}, 80), YoloLayout::V8);
  EXPECT_EQ(detect_layout({1, 84, 8400}, 0), YoloLayout::V8);
  EXPECT_EQ(detect_layout({1, 25200, 7}, 0), YoloLayout::V5);
  EXPECT_EQ(detect_layout({1, 84, 8400}, 3), std::nullopt);
  EXPECT_EQ(detect_layout({2, 84, 8400}, 80), std::nullopt);
}

// YOLOv8 [1, 4 + 2, 3]: anchors of class 0 at 0.3 and 0.5, of class 1 at 0.3. With thresholds
// [0.4, 0.2] the class-0 box at 0.3 goes and the class-1 box at 0.3 stays; without them (0.25
// for all) all three stay.
TEST(YoloDecode, PerClassThresholdsApplyToEachAnchorsClass) {
  const float data[6][3] = {{10, 20, 30}, {10, 20, 30},       {4, 4, 4},
                            {4, 4, 4},    {0.3f, 0.5f, 0.1f}, {0.1f, 0.2f, 0.3f}};
  const int shape[3] = {1, 6, 3};
  cv::Mat output(3, shape, CV_32F, const_cast<float*>(&data[0][0]));
  DecodeOptions options;
  options.layout = YoloLayout::V8;
  EXPECT_EQ(decode_yolo(output, options).size(), 3u);
  options.class_thresholds = {0.4, 0.2};
  const std::vector<RawBox> boxes = decode_yolo(output, options);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].class_id, 0);
  EXPECT_FLOAT_EQ(boxes[0].score, 0.5f);
  EXPECT_EQ(boxes[1].class_id, 1);
  EXPECT_FLOAT_EQ(boxes[1].score, 0.3f);
}

TEST(YoloDecode, NmsKeepsTheBestOfEachClass) {
  std::vector<RawBox> boxes = {{0, 0, 10, 10, 0.5f, 0},
                               {1, 1, 11, 11, 0.9f, 0},
                               {0, 0, 10, 10, 0.4f, 1},
                               {50, 50, 60, 60, 0.3f, 0}};
  const std::vector<RawBox> kept = non_max_suppression(boxes, 0.5, 10, false);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_FLOAT_EQ(kept[0].score, 0.9f);
  EXPECT_EQ(kept[1].class_id, 1);
  EXPECT_FLOAT_EQ(kept[2].score, 0.3f);
}

}  // namespace
}  // namespace lintel::detect
