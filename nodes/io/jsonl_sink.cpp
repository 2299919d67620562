// Writes one JSON Lines record per frame in the results schema (docs/formats.md, version
// 1): frame, t, source, doors, doorways, handles, boxes (empty arrays for inputs that are
// not connected), plus a `cloud` summary when a cloud is connected. A failed frame is
// written as {"frame", "t", "source", "error"}. Lines go to `<path>.partial`, flushed one
// by one; the file is renamed to `path` only when the run completes, so an aborted run
// never looks finished.
// Inputs:  doors Doors, doorways Doorways, handles Handles, boxes Boxes, cloud Cloud
//          (all optional)
// Outputs: none (sink)
// Params:  path "" (required at run time; the CLI fills it from --output)
// Example:
//   - id: results
//     type: io.jsonl_sink
//     params: {path: out/results.jsonl}
//     inputs: {doorways: stripes.doorways, cloud: crop.cloud}
#include <memory>

#include "graph/node.hpp"
#include "nodes/common/results.hpp"
#include "nodes/common/types.hpp"
#include "nodes/io/jsonl_writer.hpp"

namespace lintel::io {
namespace {

constexpr graph::Input<Doors> kDoors{"doors", "doors, written to `doors`"};
constexpr graph::Input<Doorways> kDoorways{"doorways", "open doorways, written to `doorways`"};
constexpr graph::Input<Handles> kHandles{"handles", "handles, written to `handles`"};
constexpr graph::Input<Boxes> kBoxes{"boxes", "image boxes, written to `boxes`"};
constexpr graph::Input<AnyCloud> kCloud{"cloud", "cloud summarised in the `cloud` field"};

constexpr const char* kExample = R"(- id: results
  type: io.jsonl_sink
  params: {path: out/results.jsonl}
  inputs: {doorways: stripes.doorways, cloud: crop.cloud}
)";

class JsonlSink final : public graph::Node {
 public:
  explicit JsonlSink(const graph::Params& params) : writer_(params.get_string("path")) {}

  void process(graph::ProcessContext& ctx) override {
    if (const std::string* failure = ctx.failure()) {
      writer_.write(failed_frame_line(ctx.frame(), *failure));
      return;
    }
    std::string line;
    try {
      std::optional<CloudSummary> cloud;
      if (const graph::Packet* packet = ctx.packet(kCloud.name); packet && packet->data)
        cloud = summarize_cloud(*packet);
      line = result_line(ctx.frame(), ctx.get(kDoors).get(), ctx.get(kDoorways).get(),
                         ctx.get(kHandles).get(), ctx.get(kBoxes).get(), cloud ? &*cloud : nullptr);
    } catch (const graph::NodeError& e) {
      // Keep one line per frame even when the results cannot be written, then report.
      writer_.write(failed_frame_line(ctx.frame(), e.what()));
      throw;
    }
    writer_.write(line);
  }

  void finish(bool complete) override { writer_.finish(complete); }

 private:
  JsonlWriter writer_;
};

}  // namespace

graph::NodeSpec jsonl_sink_spec() {
  return graph::SpecBuilder("io.jsonl_sink",
                            "Writes one results line per frame (JSON Lines, docs/formats.md).")
      .input(kDoors, /*optional=*/true)
      .input(kDoorways, /*optional=*/true)
      .input(kHandles, /*optional=*/true)
      .input(kBoxes, /*optional=*/true)
      .input(kCloud, /*optional=*/true)
      .param_string("path", "",
                    "results file; lines go to <path>.partial until the run completes; the CLI "
                    "sets it from --output")
      .serial()
      .sees_failed_frames()
      .example(kExample)
      .make<JsonlSink>();
}

}  // namespace lintel::io
