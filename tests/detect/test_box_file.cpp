// detect.box_file and its parser: YOLO txt and JSON box files, matched to frames by the stem of
// the frame's source file or its number, with the errors naming file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "graph/testing.hpp"
#include "nodes/common/image_types.hpp"
#include "nodes/detect/box_file.hpp"
#include "onnx_fixtures.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::detect {
namespace {

const std::vector<std::string> kNames = {"door", "handle"};

std::string error_of(std::string_view text, std::string_view format) {
  try {
    parse_box_text(text, format, 640, 480, kNames, "f.txt");
  } catch (const BoxFileError& e) {
    return e.what();
  }
  return "";
}

TEST(BoxFileParse, YoloLinesScaleToPixelsWithOptionalScore) {
  const Boxes boxes = parse_box_text("# comment\n0 0.5 0.5 0.25 0.5\n\n1 0.1 0.2 0.05 0.1 0.75\n",
                                     "yolo", 640, 480, kNames, "f.txt");
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].class_name, "door");
  EXPECT_DOUBLE_EQ(boxes[0].x0, 240);
  EXPECT_DOUBLE_EQ(boxes[0].x1, 400);
  EXPECT_DOUBLE_EQ(boxes[0].y0, 120);
  EXPECT_DOUBLE_EQ(boxes[0].y1, 360);
  EXPECT_DOUBLE_EQ(boxes[0].score, 1.0);
  EXPECT_EQ(boxes[1].class_name, "handle");
  EXPECT_NEAR(boxes[1].x0, 48, 1e-9);
  EXPECT_NEAR(boxes[1].y1, 120, 1e-9);
  EXPECT_DOUBLE_EQ(boxes[1].score, 0.75);
}

TEST(BoxFileParse, BoxesStickingOutAreClippedToTheImage) {
  const Boxes boxes = parse_box_text("0 0.02 0.98 0.1 0.1\n", "yolo", 640, 480, kNames, "f.txt");
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(boxes[0].x0, 0);
  EXPECT_NEAR(boxes[0].x1, 0.07 * 640, 1e-9);
  EXPECT_DOUBLE_EQ(boxes[0].y1, 480);
}

TEST(BoxFileParse, EmptyTextIsNoBoxes) {
  EXPECT_TRUE(parse_box_text("", "yolo", 64, 48, kNames, "f.txt").empty());
  EXPECT_TRUE(parse_box_text(" \n", "json", 64, 48, kNames, "f.json").empty());
}

TEST(BoxFileParse, MalformedYoloLinesNameFileAndLine) {
  EXPECT_NE(error_of("0 0.5 0.5 0.2 0.2\n0 0.5 0.5\n", "yolo").find("f.txt:2:"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 nan 0.2 0.2\n", "yolo").find("f.txt:1: cy is nan"), std::string::npos);
  EXPECT_NE(error_of("\n\n0 0.5 0.5 0.2 abc\n", "yolo").find("f.txt:3: h 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(
      error_of("7 0.5 0.5 0.2 0.2\n", "yolo").find("f.txt:1: class id 7 is not a known class"),
      std::string::npos);
  EXPECT_NE(error_of("door 0.5 0.5 0.2 0.2\n", "yolo").find("is not a class id"),
            std::string::npos);
  // Pixel coordinates in a YOLO file.
  EXPECT_NE(error_of("0 320 240 20 20\n", "yolo").find("outside 0..1"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0 0.2\n", "yolo").find("zero width"), std::string::npos);
  EXPECT_NE(error_of("0 0.5 0.5 0.2 0.2 1.5\n", "yolo").find("score 1.5"), std::string::npos);
}

TEST(BoxFileParse, JsonObjectArrayAndResultsLine) {
  const std::string object =
      R"({"boxes": [{"class": "door", "xyxy": [10, 20, 110, 220], "score": 0.9},
                    {"class": 1, "xyxy": [600, 400, 700, 500]}]})";
  const Boxes boxes = parse_box_text(object, "json", 640, 480, kNames, "f.json");
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0].class_name, "door");
  EXPECT_DOUBLE_EQ(boxes[0].x1, 110);
  EXPECT_DOUBLE_EQ(boxes[0].score, 0.9);
  EXPECT_EQ(boxes[1].class_name, "handle");
  EXPECT_DOUBLE_EQ(boxes[1].x1, 640);  // clipped
  EXPECT_DOUBLE_EQ(boxes[1].y1, 480);
  EXPECT_DOUBLE_EQ(boxes[1].score, 1.0);

  const Boxes bare = parse_box_text(R"([{"class": "handle", "xyxy": [1, 2, 3, 4]}])", "json", 640,
                                    480, kNames, "f.json");
  ASSERT_EQ(bare.size(), 1u);
  const std::string line =
      R"({"frame": 3, "t": 0.3, "source": "color/000003.png", "doors": [], "doorways": [],)"
      R"( "handles": [], "boxes": [{"class": "door", "xyxy": [5, 6, 50, 60], "score": 0.5}]})";
  const Boxes from_results = parse_box_text(line, "json", 640, 480, kNames, "f.json");
  ASSERT_EQ(from_results.size(), 1u);
  EXPECT_DOUBLE_EQ(from_results[0].y1, 60);
}

TEST(BoxFileParse, JsonErrorsNameTheLineOfTheBox) {
  const std::string text =
      "{\"boxes\": [\n  {\"class\": \"door\", \"xyxy\": [1, 2, 30, 40]},\n"
      "  {\"class\": \"door\",\n   \"xyxy\": [50, 2, 30, 40]}\n]}\n";
  EXPECT_NE(error_of(text, "json").find("f.txt:3: boxes[1]: empty or inverted box"),
            std::string::npos)
      << error_of(text, "json");
  EXPECT_NE(error_of("{\"boxes\": [\n{\"class\": \"window\", \"xyxy\": [1, 2, 3, 4]}]}", "json")
                .find("f.txt:2: boxes[0]: class \"window\" is not a known class name"),
            std::string::npos);
  EXPECT_NE(error_of("{\"boxes\": [\n\n{\"class\": \"door\", \"xyxy\": [1, 2, 3]}]}", "json")
                .find("f.txt:3: boxes[0]: \"xyxy\" must be 4 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("{\"boxes\": [\n{\"class\": \"door\", \"bbox\": [1, 2, 3, 4]}]}", "json")
                .find("unknown key \"bbox\""),
            std::string::npos);
  EXPECT_NE(error_of("{\"boxes\": [\n{\"class\": \"door\",\n \"xyxy\": [1, 2, NaN, 4]}]}", "json")
                .find("f.txt:3: invalid JSON"),
            std::string::npos)
      << error_of("{\"boxes\": [\n{\"class\": \"door\",\n \"xyxy\": [1, 2, NaN, 4]}]}", "json");
  EXPECT_NE(error_of(R"({"boxes": [{"class": "door", "xyxy": [700, 500, 800, 600]}]})", "json")
                .find("wholly outside the 640x480 image"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"doors": []})", "json").find("no \"boxes\" array"), std::string::npos);
  EXPECT_NE(error_of("", "xml").find("unknown box file format"), std::string::npos);
}

// --- the node -------------------------------------------------------------------------------

std::shared_ptr<const Image> image(int width, int height) {
  return std::make_shared<const Image>(Image{cv::Mat(height, width, CV_8UC3, cv::Scalar::all(0))});
}

graph::FrameInfo frame(std::int64_t number, const std::string& source) {
  graph::FrameInfo info;
  info.frame = number;
  info.seq = static_cast<std::uint64_t>(number);
  info.source = source;
  return info;
}

std::string params_for(const std::filesystem::path& folder, const std::string& more = "") {
  return testing::cat("{path: ", lintel::testing::quoted(folder), more.empty() ? "" : ", ", more,
                      "}");
}

Boxes run_node(graph::NodeHarness& node, const graph::FrameInfo& info, int width = 640,
               int height = 480) {
  node.feed("image", image(width, height));
  node.run(info);
  return *node.output<Boxes>("boxes");
}

TEST(BoxFileNode, ReadsSimulatorLabelsByTheStemOfTheSourceFile) {
  lintel::testing::TempDir dir;
  // The layout `lintel sim` writes: labels/<stem of color/NNNNNN.png>.txt + labels/classes.txt.
  dir.write("labels/classes.txt", "door\nhandle\n");
  dir.write("labels/000000.txt", "0 0.5 0.5 0.5 0.8\n1 0.7 0.5 0.05 0.05\n");
  dir.write("labels/000001.txt", "");
  graph::NodeHarness node(lintel::testing::node_registry(), "detect.box_file",
                          params_for(dir.path() / "labels"));
  const Boxes first = run_node(node, frame(0, "color/000000.png"));
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].class_name, "door");
  EXPECT_DOUBLE_EQ(first[0].x0, 160);
  EXPECT_DOUBLE_EQ(first[0].y0, 48);
  EXPECT_EQ(first[1].class_name, "handle");
  EXPECT_TRUE(run_node(node, frame(1, "color/000001.png")).empty());
  // No file for frame 2: no boxes by default.
  EXPECT_TRUE(run_node(node, frame(2, "color/000002.png")).empty());
}

TEST(BoxFileNode, ClassesFileOrderNamesTheIds) {
  lintel::testing::TempDir dir;
  dir.write("labels/classes.txt", "handle\ndoor\n");
  dir.write("labels/a.txt", "0 0.5 0.5 0.1 0.1\n");
  graph::NodeHarness node(lintel::testing::node_registry(), "detect.box_file",
                          params_for(dir.path() / "labels"));
  const Boxes boxes = run_node(node, frame(0, "a.jpg"));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].class_name, "handle");
}

TEST(BoxFileNode, FrameNumberMatchFilterAndMinScore) {
  lintel::testing::TempDir dir;
  dir.write("det/000007.json",
            R"({"boxes": [{"class": "door", "xyxy": [10, 10, 100, 200], "score": 0.9},)"
            R"( {"class": "door", "xyxy": [300, 10, 400, 200], "score": 0.2},)"
            R"( {"class": "handle", "xyxy": [80, 100, 90, 110], "score": 0.8}]})");
  graph::NodeHarness node(
      lintel::testing::node_registry(), "detect.box_file",
      params_for(dir.path() / "det", "match: frame, class_filter: door, min_score: 0.5"));
  const Boxes boxes = run_node(node, frame(7, "whatever/left_7.png"));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_DOUBLE_EQ(boxes[0].score, 0.9);
}

TEST(BoxFileNode, MissingFilePolicyError) {
  lintel::testing::TempDir dir;
  dir.write("det/000000.txt", "0 0.5 0.5 0.1 0.1\n");
  graph::NodeHarness node(lintel::testing::node_registry(), "detect.box_file",
                          params_for(dir.path() / "det", "missing: error"));
  EXPECT_EQ(run_node(node, frame(0, "color/000000.png")).size(), 1u);
  try {
    run_node(node, frame(1, "color/000001.png"));
    FAIL() << "a missing box file must fail the frame";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("no box file for frame 1"), std::string::npos) << e.what();
  }
}

TEST(BoxFileNode, CorruptLineFailsTheFrameNamingFileAndLine) {
  lintel::testing::TempDir dir;
  const auto bad = dir.write("det/000000.txt", "0 0.5 0.5 0.1 0.1\n1 0.5 0.5 0.1\n");
  graph::NodeHarness node(lintel::testing::node_registry(), "detect.box_file",
                          params_for(dir.path() / "det"));
  try {
    run_node(node, frame(0, "color/000000.png"));
    FAIL() << "a corrupt line must fail the frame";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.string() + ":2:"), std::string::npos) << e.what();
  }
}

TEST(BoxFileNode, EmptyOrMissingFolderFailsAtConstruction) {
  lintel::testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "empty");
  dir.write("only_classes/classes.txt", "door\n");
  for (const auto& folder :
       {dir.path() / "empty", dir.path() / "only_classes", dir.path() / "absent"}) {
    try {
      graph::NodeHarness node(lintel::testing::node_registry(), "detect.box_file",
                              params_for(folder));
      FAIL() << folder << " must be refused";
    } catch (const graph::NodeError& e) {
      EXPECT_NE(std::string(e.what()).find(folder.string()), std::string::npos) << e.what();
    }
  }
}

TEST(BoxFileNode, UnknownFilterClassIsAConfigurationError) {
  lintel::testing::TempDir dir;
  dir.write("det/000000.txt", "");
  EXPECT_THROW(graph::NodeHarness(lintel::testing::node_registry(), "detect.box_file",
                                  params_for(dir.path() / "det", "class_filter: window")),
               graph::NodeError);
}

}  // namespace
}  // namespace lintel::detect
