// io.rosbag_sink and ros.publisher through graph::NodeHarness (docs/ros.md "Bag output",
// "Markers"): one Results and one MarkerArray per frame at the frame's stamp, the input bag
// copied first, `.partial` until a complete finish, failed frames recorded; ros.publisher
// refuses to start without ros::init. No master is needed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "graph/testing.hpp"
#include "nodes/common/results.hpp"
#include "tests/helpers.hpp"
#include "tests/ros_publish/bag_reader.hpp"

namespace lintel::ros1 {
graph::NodeSpec publisher_spec();
graph::NodeSpec rosbag_sink_spec();
}  // namespace lintel::ros1

namespace lintel {
namespace {

namespace fs = std::filesystem;
using graph::NodeHarness;
using testing::BagMessage;
using testing::read_bag;
using testing::TempDir;

const graph::Registry& ros_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    r.add(ros1::publisher_spec());
    r.add(ros1::rosbag_sink_spec());
    return r;
  }();
  return registry;
}

// "{path: "<out>", <extra>}"; `extra` is more YAML params, e.g. "compression: bz2".
std::string sink_params(const fs::path& out, const std::string& extra = "") {
  std::ostringstream yaml;
  yaml << "{path: \"" << out.string() << '"';
  if (!extra.empty()) yaml << ", " << extra;
  yaml << '}';
  return yaml.str();
}

// `name: "<path>"` for sink_params' extra.
std::string path_param(const char* name, const fs::path& path) {
  std::ostringstream yaml;
  yaml << name << ": \"" << path.string() << '"';
  return yaml.str();
}

graph::FrameInfo frame_info(std::int64_t frame, double t) {
  graph::FrameInfo info;
  info.seq = static_cast<std::uint64_t>(frame);
  info.frame = frame;
  info.t = t;
  std::string source = "/points@";
  source += std::to_string(t);
  info.source = source;
  return info;
}

Door door_at(double x, const std::string& state) {
  Door door;
  door.center = {x, 0.5, 1.0};
  door.normal = {-1, 0, 0};
  door.width = 0.9;
  door.height = 2.0;
  door.corners = {{x, 0.05, 0}, {x, 0.95, 0}, {x, 0.95, 2}, {x, 0.05, 2}};
  door.state = state;
  door.angle_deg = state == "closed" ? 0 : 30;
  door.score = 0.8;
  return door;
}

std::vector<BagMessage> on_topic(const std::vector<BagMessage>& messages,
                                 const std::string& topic) {
  std::vector<BagMessage> out;
  for (const BagMessage& m : messages)
    if (m.topic == topic) out.push_back(m);
  return out;
}

TEST(RosbagSink, WritesOneResultsAndOneMarkerArrayPerFrameThenRenames) {
  TempDir dir;
  const fs::path out = dir.path() / "nested" / "results.bag";
  {
    NodeHarness sink(ros_registry(), "io.rosbag_sink", sink_params(out));
    for (int i = 0; i < 3; ++i) {
      sink.feed("doors", std::make_shared<const Doors>(Doors{door_at(2.0 + i, "closed")}));
      sink.run(frame_info(10 + i, 100.0 + 0.5 * i));
      EXPECT_FALSE(fs::exists(out)) << "finished-looking bag before the run completed";
      EXPECT_TRUE(fs::exists(out.string() + ".partial"));
    }
    sink.finish(true);
  }
  ASSERT_TRUE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));

  const std::vector<BagMessage> messages = read_bag(out.string());
  const auto results = on_topic(messages, "/lintel/results");
  const auto markers = on_topic(messages, "/lintel/markers");
  ASSERT_EQ(results.size(), 3u);
  ASSERT_EQ(markers.size(), 3u);
  EXPECT_EQ(messages.size(), 6u);
  for (int i = 0; i < 3; ++i) {
    const BagMessage& r = results[i];
    EXPECT_EQ(r.datatype, "lintel_msgs/Results");
    EXPECT_EQ(r.frame, 10 + i);
    EXPECT_NEAR(r.time, 100.0 + 0.5 * i, 1e-6);
    EXPECT_NEAR(r.stamp, 100.0 + 0.5 * i, 1e-6);
    EXPECT_EQ(r.tf_frame, "base_link");
    ASSERT_EQ(r.doors.size(), 1u);
    EXPECT_DOUBLE_EQ(r.doors[0].center.x(), 2.0 + i);
    EXPECT_EQ(r.doors[0].corners.size(), 4u);
    const BagMessage& m = markers[i];
    EXPECT_EQ(m.datatype, "visualization_msgs/MarkerArray");
    EXPECT_NEAR(m.time, r.time, 1e-9);
    ASSERT_FALSE(m.marker_actions.empty());
    EXPECT_EQ(m.marker_actions[0], 3);       // DELETEALL first
    EXPECT_GE(m.marker_actions.size(), 4u);  // outline, normal, label after it
  }
}

TEST(RosbagSink, AbortedRunLeavesOnlyAReadablePartialBag) {
  TempDir dir;
  const fs::path out = dir.path() / "results.bag";
  std::ofstream(out) << "from an earlier run";  // must not survive as if finished
  {
    NodeHarness sink(ros_registry(), "io.rosbag_sink", sink_params(out));
    EXPECT_FALSE(fs::exists(out));
    sink.run(frame_info(0, 5.0));
    sink.run(frame_info(1, 5.1));
    sink.finish(false);
  }
  EXPECT_FALSE(fs::exists(out));
  const fs::path partial = out.string() + ".partial";
  ASSERT_TRUE(fs::exists(partial));
  EXPECT_EQ(on_topic(read_bag(partial.string()), "/lintel/results").size(), 2u);
}

TEST(RosbagSink, CopiesTheInputBagFirstSoResultsSitNextToItsTopics) {
  TempDir dir;
  const fs::path input = dir.path() / "input.bag";
  testing::write_chatter_bag(input.string(), 3);  // /chatter at 1, 2, 3 s
  const fs::path out = dir.path() / "replay.bag";
  {
    NodeHarness sink(ros_registry(), "io.rosbag_sink",
                     sink_params(out, path_param("input_bag", input) +
                                          ", markers_topic: /viz, compression: bz2"));
    sink.run(frame_info(0, 1.5));
    sink.run(frame_info(1, 2.5));
    sink.finish(true);
  }
  const std::vector<BagMessage> messages = read_bag(out.string());
  ASSERT_EQ(messages.size(), 7u);
  std::vector<std::string> order;
  for (const BagMessage& m : messages) order.push_back(m.topic);
  // Time order: chatter 1, results+viz 1.5, chatter 2, results+viz 2.5, chatter 3.
  EXPECT_EQ(order[0], "/chatter");
  EXPECT_EQ(order[3], "/chatter");
  EXPECT_EQ(order[6], "/chatter");
  EXPECT_EQ(on_topic(messages, "/viz").size(), 2u);
  EXPECT_EQ(on_topic(messages, "/lintel/results").size(), 2u);
  EXPECT_EQ(on_topic(messages, "/chatter")[2].text, "hello 2");
  EXPECT_EQ(on_topic(messages, "/chatter")[0].datatype, "std_msgs/String");
}

TEST(RosbagSink, FailedAndUnwritableFramesAreRecordedWithTheirError) {
  TempDir dir;
  const fs::path out = dir.path() / "results.bag";
  const graph::NodeSpec& spec = *ros_registry().find("io.rosbag_sink");
  ASSERT_TRUE(spec.sees_failed_frames);
  auto sink = spec.make_node(graph::resolve_params(spec, sink_params(out)));
  // A failed frame, the way the executor delivers it: no inputs, a failure message.
  const std::vector<const graph::Packet*> inputs(spec.inputs.size(), nullptr);
  const std::string failure = "node 'crop' (cloud.crop_box): min must not exceed max";
  const graph::FrameInfo frame = frame_info(7, 0.0);  // t = 0 is recorded at 1 ns
  graph::ProcessContext ctx(spec, frame, inputs.data(), nullptr, &failure);
  sink->process(ctx);
  // A NaN width fails its frame but keeps a Results saying why.
  Doorway doorway;
  doorway.width = std::numeric_limits<double>::quiet_NaN();
  const graph::Packet doorways{std::make_shared<const Doorways>(Doorways{doorway}),
                               &graph::port_type<Doorways>()};
  std::vector<const graph::Packet*> with_doorway(spec.inputs.size(), nullptr);
  for (std::size_t i = 0; i < spec.inputs.size(); ++i)
    if (spec.inputs[i].name == "doorways") with_doorway[i] = &doorways;
  const graph::FrameInfo next = frame_info(8, 0.1);
  graph::ProcessContext bad(spec, next, with_doorway.data(), nullptr, nullptr);
  try {
    sink->process(bad);
    FAIL() << "a NaN width was written";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("doorways[0].width is not finite"), std::string::npos)
        << e.what();
  }
  sink->finish(true);

  const auto results = on_topic(read_bag(out.string()), "/lintel/results");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].frame, 7);
  EXPECT_EQ(results[0].error, failure);
  EXPECT_NEAR(results[0].time, 1e-9, 1e-12);
  EXPECT_EQ(results[0].stamp, 0.0);
  EXPECT_EQ(results[1].frame, 8);
  EXPECT_NE(results[1].error.find("doorways[0].width"), std::string::npos);
  EXPECT_TRUE(results[1].doorways.empty());
  const auto markers = on_topic(read_bag(out.string()), "/lintel/markers");
  ASSERT_EQ(markers.size(), 2u);
  EXPECT_EQ(markers[0].marker_actions, std::vector<int>{3});  // only clears
}

TEST(RosbagSink, NeedsAPathAndAReadableInputBag) {
  try {
    NodeHarness sink(ros_registry(), "io.rosbag_sink");
    FAIL() << "accepted an empty path";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find("set `path`"), std::string::npos) << e.what();
  }
  TempDir dir;
  const fs::path missing = dir.path() / "missing.bag";
  try {
    NodeHarness sink(ros_registry(), "io.rosbag_sink",
                     sink_params(dir.path() / "out.bag", path_param("input_bag", missing)));
    FAIL() << "accepted a missing input bag";
  } catch (const graph::NodeError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
}

TEST(RosPublisher, SaysToUseLintelRosWhenRosIsNotInitialised) {
  try {
    NodeHarness publisher(ros_registry(), "ros.publisher");
    FAIL() << "ros.publisher started without ros::init";
  } catch (const graph::NodeError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("ROS is not initialised"), std::string::npos) << message;
    EXPECT_NE(message.find("lintel ros"), std::string::npos) << message;
  }
}

TEST(RosPublisher, DeclaresTheSameResultInputsAsTheJsonlSink) {
  for (const char* type : {"ros.publisher", "io.rosbag_sink"}) {
    const graph::NodeSpec& spec = *ros_registry().find(type);
    std::vector<std::string> names;
    for (const graph::PortSpec& port : spec.inputs) {
      names.push_back(port.name);
      EXPECT_TRUE(port.optional) << type << " " << port.name;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"doors", "doorways", "handles", "boxes"})) << type;
    EXPECT_TRUE(spec.outputs.empty());
    EXPECT_EQ(spec.concurrency, graph::Concurrency::Serial);
    EXPECT_FALSE(spec.example.empty());
  }
}

}  // namespace
}  // namespace lintel
