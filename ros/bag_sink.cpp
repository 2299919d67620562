// Writes each frame's results into a ROS 1 bag (docs/ros.md "Bag output"): a lintel_msgs/Results
// and a visualization_msgs/MarkerArray per frame at the frame's stamp, after a copy of every
// message of `input_bag` when one is given, so the results sit next to the input topics and
// `rosbag play` + RViz replay both. Written to `<path>.partial`, renamed to `path` only when the
// run completes (like io.jsonl_sink). A failed frame writes a Results with `error` set and a
// MarkerArray that only clears.
// Inputs:  doors Doors, doorways Doorways, handles Handles, boxes Boxes (all optional)
// Outputs: none (sink)
// Params:  path "" (required), input_bag "", markers_topic "/lintel/markers",
//          results_topic "/lintel/results" ("" = not written), compression lz4,
//          world_frame "odom", base_frame "base_link"
// Example:
//   - id: bag
//     type: io.rosbag_sink
//     params: {path: out/results.bag, input_bag: recording.bag}
//     inputs: {doors: measure.doors, doorways: stripes.doorways}
#include <memory>
#include <stdexcept>

#include "graph/node.hpp"
#include "ros/frames.hpp"
#include "ros/results_bag.hpp"
#include "ros/sink_inputs.hpp"

namespace lintel::ros1 {
namespace {

constexpr const char* kExample = R"(- id: bag
  type: io.rosbag_sink
  params: {path: out/results.bag, input_bag: recording.bag}
  inputs: {doors: measure.doors, doorways: stripes.doorways}
)";

std::unique_ptr<ResultsBagWriter> make_writer(const graph::Params& params) {
  ResultsBagOptions options;
  options.path = params.get_string("path");
  options.input_bag = params.get_string("input_bag");
  options.topics = {params.get_string("markers_topic"), params.get_string("results_topic")};
  options.frames = result_frames(params);
  options.compression = params.get_string("compression");
  if (options.path.empty()) throw graph::NodeError("io.rosbag_sink: no output bag: set `path`");
  try {
    return std::make_unique<ResultsBagWriter>(options);
  } catch (const RosError& e) {
    throw graph::NodeError(std::string("io.rosbag_sink: ") + e.what());
  }
}

class BagSink final : public graph::Node {
 public:
  explicit BagSink(const graph::Params& params) : writer_(make_writer(params)) {}

  void process(graph::ProcessContext& ctx) override {
    const SinkFrame frame = read_sink_frame(ctx);
    try {
      writer_->write(frame.view);
    } catch (const std::invalid_argument& e) {
      // Keep one Results per frame even when this frame's cannot be written, then report.
      write_failure(frame.view.frame, e.what());
      throw graph::NodeError(std::string("io.rosbag_sink: ") + e.what());
    } catch (const RosError& e) {
      throw graph::NodeError(std::string("io.rosbag_sink: ") + e.what());
    }
  }

  void finish(bool complete) override {
    try {
      writer_->finish(complete);
    } catch (const RosError& e) {
      throw graph::NodeError(std::string("io.rosbag_sink: ") + e.what());
    }
  }

 private:
  void write_failure(const graph::FrameInfo& info, const std::string& error) {
    FrameResults failed;
    failed.frame = info;
    failed.error = error;
    try {
      writer_->write(failed);
    } catch (const std::invalid_argument&) {
      // The stamp itself is bad (t negative or not finite): the frame cannot be recorded.
    } catch (const RosError& e) {
      throw graph::NodeError(std::string("io.rosbag_sink: ") + e.what());
    }
  }

  std::unique_ptr<ResultsBagWriter> writer_;
};

}  // namespace

graph::NodeSpec rosbag_sink_spec() {
  graph::SpecBuilder builder("io.rosbag_sink",
                             "Writes results and RViz markers into a ROS 1 bag (docs/ros.md).");
  add_result_inputs(builder)
      .param_string("path", "", "output bag; written as <path>.partial until the run completes")
      .param_string("input_bag", "",
                    "bag whose messages are copied in first (\"\" = none), for replay")
      .param_string("markers_topic", "/lintel/markers",
                    "visualization_msgs/MarkerArray topic; \"\" = not written")
      .param_string("results_topic", "/lintel/results",
                    "lintel_msgs/Results topic; \"\" = not written")
      .param_enum("compression", "lz4", {"none", "lz4", "bz2"}, "chunk compression")
      .serial()
      .sees_failed_frames()
      .example(kExample);
  return builder.make<BagSink>();
}

}  // namespace lintel::ros1
