// Concatenates the last N scans of a static scene (Rusu et al. 2009, section VII: "take a new
// scan and simply concatenate the previous dataset with the new one to obtain more point hits
// on the door handle"). Serial: frames arrive in order. The clouds must be in one frame in
// which the scene is static (the base frame of a robot that stands still, or the world
// frame). A change of point type resets the history.
// Inputs:  cloud  Cloud  one scan
// Outputs: cloud  Cloud  the concatenation of the last `scans` scans (same point type)
// Params:  scans 2
// Example:
//   - id: merged
//     type: laser.merge_scans
//     params: {scans: 2}
//     inputs: {cloud: crop.cloud}
#include <deque>

#include "nodes/cloud/dispatch.hpp"

namespace lintel::laser {
namespace {

constexpr graph::Input<AnyCloud> kIn{"cloud", "one scan of a static scene"};
constexpr graph::Output<AnyCloud> kOut{"cloud", "the last `scans` scans concatenated"};

constexpr const char* kExample = R"(- id: merged
  type: laser.merge_scans
  params: {scans: 2}
  inputs: {cloud: crop.cloud}
)";

class MergeScans final : public graph::Node {
 public:
  explicit MergeScans(const graph::Params& params)
      : scans_(static_cast<std::size_t>(params.get_int("scans"))) {}

  void process(graph::ProcessContext& ctx) override {
    const graph::Packet* packet = ctx.packet(kIn.name);
    if (packet == nullptr || !packet->data) throw graph::NodeError("input 'cloud' is empty");
    if (!history_.empty() && history_.front().type != packet->type) history_.clear();
    history_.push_back(*packet);
    while (history_.size() > scans_) history_.pop_front();
    ctx.set_packet(kOut.name, cloud::visit_cloud(*packet, [this](const auto& latest) {
                     using Cloud = std::decay_t<decltype(latest)>;
                     auto out = cloud::empty_like(latest);
                     for (const graph::Packet& old : history_)
                       *out += *std::static_pointer_cast<const Cloud>(old.data);
                     out->is_dense = false;
                     return cloud::cloud_packet(out);
                   }));
  }

 private:
  std::size_t scans_;
  std::deque<graph::Packet> history_;
};

}  // namespace

graph::NodeSpec merge_scans_spec() {
  return graph::SpecBuilder("laser.merge_scans",
                            "Concatenates the last N scans of a static scene (Rusu et al. VII).")
      .input(kIn)
      .output(kOut, std::string(kIn.name))
      .param_int("scans", 2, "scans", 1, 100, "how many of the latest scans to concatenate")
      .serial()
      .example(kExample)
      .make<MergeScans>();
}

}  // namespace lintel::laser
