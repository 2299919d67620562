// Joins the boxes of several stages into one list (e.g. door boxes from image.door_pairs and
// handle boxes from image.handle_grow), in input order, so one results sink writes them all.
// Inputs:  a Boxes; b Boxes; c Boxes (optional); d Boxes (optional)
// Outputs: boxes Boxes   a, then b, c, d
// Params:  none
// Example:
//   - id: boxes
//     type: image.merge_boxes
//     inputs: {a: pairs.boxes, b: handle.boxes}
#include "graph/node.hpp"
#include "nodes/common/results.hpp"

namespace lintel::image {
namespace {

constexpr graph::Input<Boxes> kA{"a", "first boxes"};
constexpr graph::Input<Boxes> kB{"b", "second boxes"};
constexpr graph::Input<Boxes> kC{"c", "third boxes"};
constexpr graph::Input<Boxes> kD{"d", "fourth boxes"};
constexpr graph::Output<Boxes> kOut{"boxes", "all boxes, in input order"};

constexpr const char* kExample = R"(- id: boxes
  type: image.merge_boxes
  inputs: {a: pairs.boxes, b: handle.boxes}
)";

class MergeBoxes final : public graph::Node {
 public:
  explicit MergeBoxes(const graph::Params&) {}

  void process(graph::ProcessContext& ctx) override {
    Boxes all;
    for (const auto* port : {&kA, &kB, &kC, &kD})
      if (const auto boxes = ctx.get(*port)) all.insert(all.end(), boxes->begin(), boxes->end());
    ctx.emplace(kOut, std::move(all));
  }
};

}  // namespace

graph::NodeSpec merge_boxes_spec() {
  return graph::SpecBuilder("image.merge_boxes", "Joins the boxes of several stages into one list.")
      .input(kA)
      .input(kB)
      .input(kC, /*optional=*/true)
      .input(kD, /*optional=*/true)
      .output(kOut)
      .example(kExample)
      .make<MergeBoxes>();
}

}  // namespace lintel::image
