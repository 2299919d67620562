// Publishes each frame's results on ROS topics (docs/ros.md "Markers", "Results message"): a
// visualization_msgs/MarkerArray (a DELETEALL marker, then door outlines, normals, labels,
// handles and doorways) and a lintel_msgs/Results, both stamped with the frame's time (the
// input message's header stamp) in the results' tf frame. A failed frame publishes a Results
// with `error` set and a MarkerArray that only clears. Needs ros::init (the `lintel ros`
// command) and a reachable master; says so and stops otherwise.
// Inputs:  doors Doors, doorways Doorways, handles Handles, boxes Boxes (all optional)
// Outputs: none (sink)
// Params:  markers_topic "/lintel/markers", results_topic "/lintel/results" ("" = not
//          published; "~name" = private to the node), world_frame "odom",
//          base_frame "base_link"
// Example:
//   - id: publish
//     type: ros.publisher
//     params: {markers_topic: /lintel/markers, world_frame: odom}
//     inputs: {doors: measure.doors, handles: measure.handles}
#include <memory>
#include <stdexcept>

#include "graph/node.hpp"
#include "ros/frames.hpp"
#include "ros/publisher.hpp"
#include "ros/sink_inputs.hpp"

namespace lintel::ros1 {
namespace {

constexpr const char* kExample = R"(- id: publish
  type: ros.publisher
  params: {markers_topic: /lintel/markers, world_frame: odom}
  inputs: {doors: measure.doors, handles: measure.handles}
)";

std::unique_ptr<ResultsPublisher> make_publisher(const graph::Params& params) {
  try {
    return std::make_unique<ResultsPublisher>(
        ResultTopics{params.get_string("markers_topic"), params.get_string("results_topic")},
        result_frames(params));
  } catch (const RosError& e) {
    throw graph::NodeError(std::string("ros.publisher: ") + e.what());
  }
}

class PublishSink final : public graph::Node {
 public:
  explicit PublishSink(const graph::Params& params) : publisher_(make_publisher(params)) {}

  void process(graph::ProcessContext& ctx) override {
    const SinkFrame frame = read_sink_frame(ctx);
    try {
      publisher_->publish(frame.view);
    } catch (const std::invalid_argument& e) {
      publish_failure(frame.view.frame, e.what());
      throw graph::NodeError(std::string("ros.publisher: ") + e.what());
    }
  }

 private:
  // Still clears the frame's markers and says the frame failed.
  void publish_failure(const graph::FrameInfo& info, const std::string& error) {
    FrameResults failed;
    failed.frame = info;
    failed.error = error;
    try {
      publisher_->publish(failed);
    } catch (const std::invalid_argument&) {
      // The stamp itself is bad (t negative or not finite): nothing can be sent.
    }
  }

  std::unique_ptr<ResultsPublisher> publisher_;
};

}  // namespace

graph::NodeSpec publisher_spec() {
  graph::SpecBuilder builder("ros.publisher",
                             "Publishes results as RViz markers and lintel_msgs/Results.");
  add_result_inputs(builder)
      .param_string("markers_topic", "/lintel/markers",
                    "visualization_msgs/MarkerArray topic; \"\" = not published")
      .param_string("results_topic", "/lintel/results",
                    "lintel_msgs/Results topic; \"\" = not published")
      .serial()
      .sees_failed_frames()
      .example(kExample);
  return builder.make<PublishSink>();
}

}  // namespace lintel::ros1
