// io.jsonl_sink and the results writer: the schema of docs/formats.md, the .partial file
// that becomes the results file only on a complete run, and error lines for failed frames.
#include <gtest/gtest.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <limits>
#include <nlohmann/json.hpp>

#include "graph/testing.hpp"
#include "node_test_utils.hpp"
#include "nodes/common/results.hpp"
#include "nodes/io/jsonl_writer.hpp"

namespace lintel {
namespace {

namespace fs = std::filesystem;
using graph::NodeHarness;
using nlohmann::json;
using testing::node_registry;
using testing::quoted;
using testing::read_lines;
using testing::TempDir;

graph::FrameInfo frame_info(std::int64_t frame, double t, std::string source) {
  graph::FrameInfo info;
  info.seq = static_cast<std::uint64_t>(frame);
  info.frame = frame;
  info.t = t;
  info.source = std::move(source);
  return info;
}

Door sample_door() {
  Door door;
  door.center = {3.0, 0.5, 1.0};
  door.normal = {-1, 0, 0};
  door.width = 0.9;
  door.height = 2.0;
  door.corners = {{3, 0.05, 0}, {3, 0.95, 0}, {3, 0.95, 2}, {3, 0.05, 2}};
  door.state = "ajar";
  door.angle_deg = 12.5;
  door.score = 0.8;
  door.handle = Handle{{2.95, 0.85, 1.0}, {0, 1, 0}, 0.6, "", 0, std::nullopt, ""};
  return door;
}

TEST(JsonlSink, RequiresAnOutputPath) {
  try {
    NodeHarness sink(node_registry(), "io.jsonl_sink");
    FAIL() << "accepted an empty path";
  } catch (const graph::NodeError& e) {
    EXPECT_STREQ(e.what(), "no output file: pass --output FILE");
  }
}

TEST(JsonlSink, WritesTheSchemaToPartialThenRenamesOnCompletion) {
  TempDir dir;
  const fs::path out = dir.path() / "nested" / "folder" / "results.jsonl";
  NodeHarness sink(node_registry(), "io.jsonl_sink", "{path: " + quoted(out) + "}");
  sink.feed("doors", std::make_shared<const Doors>(Doors{sample_door()}));
  sink.feed("doorways",
            std::make_shared<const Doorways>(Doorways{Doorway{{3, 0, 0}, {1, 0, 0}, 0.9, 0.7}}));
  sink.feed("boxes", std::make_shared<const Boxes>(Boxes{Box{"handle", 10, 20, 30, 40, 0.5}}));
  auto cloud = std::make_shared<CloudXYZ>(2, 2);  // organised 2 x 2, one NaN
  (*cloud)[0] = pcl::PointXYZ(1, -2, 0.5);
  (*cloud)[1] = pcl::PointXYZ(-1, 4, 0.25);
  (*cloud)[2] = pcl::PointXYZ(0, 0, 3);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  (*cloud)[3] = pcl::PointXYZ(nan, nan, nan);
  sink.feed("cloud", std::shared_ptr<const CloudXYZ>(cloud));

  sink.run(frame_info(3, 0.25, "cloud/000003.pcd"));
  // Flushed per line: the line is on disk before the run ends, in the .partial file only.
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(read_lines(fs::path(out.string() + ".partial")).size(), 1u);
  sink.run(frame_info(4, 0.5, "cloud/000004.pcd"));
  sink.finish(true);
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  const auto lines = read_lines(out);
  ASSERT_EQ(lines.size(), 2u);

  const json line = json::parse(lines[0]);
  EXPECT_EQ(line["frame"], 3);
  EXPECT_EQ(line["t"], 0.25);
  EXPECT_EQ(line["source"], "cloud/000003.pcd");
  ASSERT_EQ(line["doors"].size(), 1u);
  const json& door = line["doors"][0];
  EXPECT_EQ(door["center"], json::array({3.0, 0.5, 1.0}));
  EXPECT_EQ(door["normal"], json::array({-1.0, 0.0, 0.0}));
  EXPECT_EQ(door["width"], 0.9);
  EXPECT_EQ(door["height"], 2.0);
  ASSERT_EQ(door["corners"].size(), 4u);
  EXPECT_EQ(door["corners"][2], json::array({3.0, 0.95, 2.0}));
  EXPECT_EQ(door["state"], "ajar");
  EXPECT_EQ(door["angle_deg"], 12.5);
  EXPECT_EQ(door["score"], 0.8);
  EXPECT_EQ(door["handle"]["position"], json::array({2.95, 0.85, 1.0}));
  EXPECT_EQ(door["handle"]["axis"], json::array({0.0, 1.0, 0.0}));
  EXPECT_EQ(door["handle"]["score"], 0.6);
  EXPECT_FALSE(door["handle"].contains("cue"));  // the detector did not say
  EXPECT_FALSE(door.contains("attributes"));
  EXPECT_EQ(line["doorways"][0]["width"], 0.9);
  EXPECT_EQ(line["doorways"][0]["center"], json::array({3.0, 0.0, 0.0}));
  EXPECT_EQ(line["handles"], json::array());  // not connected: empty, but present
  EXPECT_EQ(line["boxes"][0]["class"], "handle");
  EXPECT_EQ(line["boxes"][0]["xyxy"], json::array({10.0, 20.0, 30.0, 40.0}));
  // Cloud extension: 4 points, 3 finite, bounding box of the finite ones (exact in float).
  const json& summary = line["cloud"];
  EXPECT_EQ(summary["points"], 4);
  EXPECT_EQ(summary["finite"], 3);
  EXPECT_EQ(summary["width"], 2);
  EXPECT_EQ(summary["height"], 2);
  EXPECT_EQ(summary["min"], json::array({-1.0, -2.0, 0.25}));
  EXPECT_EQ(summary["max"], json::array({1.0, 4.0, 3.0}));
  EXPECT_EQ(json::parse(lines[1])["frame"], 4);
}

TEST(JsonlSink, UnconnectedInputsGiveEmptyArraysAndNoCloudField) {
  TempDir dir;
  const fs::path out = dir.path() / "results.jsonl";
  NodeHarness sink(node_registry(), "io.jsonl_sink", "{path: " + quoted(out) + "}");
  sink.run(frame_info(0, 0, "a.pcd"));
  sink.finish(true);
  const json line = json::parse(read_lines(out).at(0));
  for (const char* key : {"doors", "doorways", "handles", "boxes"})
    EXPECT_EQ(line[key], json::array()) << key;
  EXPECT_FALSE(line.contains("cloud"));
  EXPECT_FALSE(line.contains("error"));
}

TEST(JsonlSink, AllNaNCloudHasNullBounds) {
  TempDir dir;
  const fs::path out = dir.path() / "results.jsonl";
  NodeHarness sink(node_registry(), "io.jsonl_sink", "{path: " + quoted(out) + "}");
  auto cloud = std::make_shared<CloudXYZI>();
  pcl::PointXYZI p;
  p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  cloud->push_back(p);
  sink.feed("cloud", std::shared_ptr<const CloudXYZI>(cloud));
  sink.run(frame_info(0, 0, "a.pcd"));
  sink.finish(true);
  const json summary = json::parse(read_lines(out).at(0))["cloud"];
  EXPECT_EQ(summary["points"], 1);
  EXPECT_EQ(summary["finite"], 0);
  EXPECT_TRUE(summary["min"].is_null());
  EXPECT_TRUE(summary["max"].is_null());
}

TEST(JsonlSink, AbortedRunLeavesOnlyThePartialFile) {
  TempDir dir;
  const fs::path out = dir.path() / "results.jsonl";
  NodeHarness sink(node_registry(), "io.jsonl_sink", "{path: " + quoted(out) + "}");
  sink.run(frame_info(0, 0, "a.pcd"));
  sink.finish(false);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(read_lines(out.string() + ".partial").size(), 1u);
}

TEST(JsonlSink, FailedFramesAreWrittenAsErrorLines) {
  TempDir dir;
  const fs::path out = dir.path() / "results.jsonl";
  // Drive the sink the way the executor does for a failed frame: no inputs, a failure.
  const graph::NodeSpec& spec = *node_registry().find("io.jsonl_sink");
  ASSERT_TRUE(spec.sees_failed_frames);
  auto sink = spec.make_node(graph::resolve_params(spec, "{path: " + quoted(out) + "}"));
  const std::vector<const graph::Packet*> inputs(spec.inputs.size(), nullptr);
  const std::string failure = "node 'crop' (cloud.crop_box): min must not exceed max";
  const graph::FrameInfo frame = frame_info(7, 1.5, "cloud/000007.pcd");
  graph::ProcessContext ctx(spec, frame, inputs.data(), nullptr, &failure);
  sink->process(ctx);
  sink->finish(true);

  const json line = json::parse(read_lines(out).at(0));
  EXPECT_EQ(line, json::parse(R"({"frame": 7, "t": 1.5, "source": "cloud/000007.pcd",
                                  "error": "node 'crop' (cloud.crop_box): min must not exceed max"})"));
  // The lower-level function gives the same line.
  EXPECT_EQ(json::parse(io::failed_frame_line(frame, failure)), line);
}

TEST(JsonlSink, NonFiniteResultsFailTheFrameButKeepItsLine) {
  TempDir dir;
  const fs::path out = dir.path() / "results.jsonl";
  NodeHarness sink(node_registry(), "io.jsonl_sink", "{path: " + quoted(out) + "}");
  Doorway doorway;
  doorway.width = std::numeric_limits<double>::quiet_NaN();
  sink.feed("doorways", std::make_shared<const Doorways>(Doorways{doorway}));
  try {
    sink.run(frame_info(2, 0.2, "b.pcd"));
    FAIL() << "a NaN width was written";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("doorways[0].width is not finite"), std::string::npos)
        << e.what();
  }
  sink.finish(true);
  const json line = json::parse(read_lines(out).at(0));
  EXPECT_EQ(line["frame"], 2);
  EXPECT_NE(line["error"].get<std::string>().find("doorways[0].width"), std::string::npos);
  EXPECT_FALSE(line.contains("doorways"));
}

TEST(JsonlWriter, DoorAttributesAndHandleCueAreWrittenWhenGiven) {
  Door door = sample_door();
  door.handle->cue = "geometry";
  door.handle->points = 14;
  door.attributes = DoorAttributes{-0.45, 0.45, 0.0, 2.0, 1.7, 5400, 1.9, 2.0, true};
  const Doors doors{door};
  const json line = json::parse(
      io::result_line(frame_info(0, 0.0, "a.pcd"), &doors, nullptr, nullptr, nullptr, nullptr));
  const json& out = line["doors"][0];
  EXPECT_EQ(out["handle"]["cue"], "geometry");
  EXPECT_EQ(out["handle"]["points"], 14);
  EXPECT_EQ(out["attributes"]["inliers"], 5400);
  EXPECT_DOUBLE_EQ(out["attributes"]["area_m2"].get<double>(), 1.7);
  EXPECT_DOUBLE_EQ(out["attributes"]["left_edge_height"].get<double>(), 1.9);
  EXPECT_TRUE(out["attributes"]["wall_seen"].get<bool>());
}

TEST(JsonlWriter, ResultLineOfNothingHasTheFourArrays) {
  const json line = json::parse(
      io::result_line(frame_info(1, 0.1, "x.pcd"), nullptr, nullptr, nullptr, nullptr, nullptr));
  EXPECT_EQ(line, json::parse(R"({"frame": 1, "t": 0.1, "source": "x.pcd", "frame_id": "base",
                                  "doors": [], "doorways": [], "handles": [], "boxes": []})"));
}

// Every line says which frame its coordinates are in; world-frame doors (a node that applied
// the odometry) make it "world", and doors that disagree are refused rather than mislabelled.
TEST(JsonlWriter, FrameIdFollowsTheDoorsAndRefusesAMix) {
  Doors doors(2);
  doors[0].world_frame = doors[1].world_frame = true;
  doors[0].width_seen = false;
  doors[0].height_seen = true;
  const json line = json::parse(
      io::result_line(frame_info(1, 0.1, "x.png"), &doors, nullptr, nullptr, nullptr, nullptr));
  EXPECT_EQ(line["frame_id"], "world");
  EXPECT_FALSE(line["doors"][0]["width_seen"].get<bool>());
  EXPECT_TRUE(line["doors"][0]["height_seen"].get<bool>());
  EXPECT_FALSE(line["doors"][1].contains("width_seen"));
  doors[1].world_frame = false;
  EXPECT_THROW(
      io::result_line(frame_info(1, 0.1, "x.png"), &doors, nullptr, nullptr, nullptr, nullptr),
      graph::NodeError);
}

}  // namespace
}  // namespace lintel
