// Maps what the 2D chain found at the working resolution (image.resize) back into the input
// image's pixels, so results and overlay pictures are in the photo's own coordinates (docs/
// formats.md: boxes are pixels of the image named by `source`). The scale per axis is the
// ratio of the two images' sizes, which is exactly the one image.resize applied (cv::resize,
// pixel centres at integer coordinates: x_input = (x_working + 0.5) sx - 0.5).
// Departures: none from the poster (section A has no working resolution; see image.resize).
// Inputs:  input       Image             the image given to image.resize (for its size)
//          working     Image             the image the chain ran on (for its size)
//          boxes       Boxes             (optional) clamped to the input image
//          candidates  DoorCandidates2D  (optional) edges and top edge mapped, score kept
//          segments    Segments2D        (optional)
//          edges       Image             (optional) edge map, enlarged with INTER_NEAREST
// Outputs: boxes, candidates, segments, edges: the same in input pixels (empty when the
//          input is not connected)
// Params:  none
// Example:
//   - id: to_input
//     type: image.map_to_input
//     inputs: {input: input.image, working: work.image, boxes: boxes.boxes,
//              candidates: pairs.candidates}
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {
namespace {

constexpr graph::Input<Image> kInput{"input", "the image at its own size (for its size)"};
constexpr graph::Input<Image> kWorking{"working", "the working image (image.resize)"};
constexpr graph::Input<Boxes> kBoxesIn{"boxes", "boxes in working pixels"};
constexpr graph::Input<DoorCandidates2D> kCandidatesIn{"candidates",
                                                       "door line pairs in working pixels"};
constexpr graph::Input<Segments2D> kSegmentsIn{"segments", "segments in working pixels"};
constexpr graph::Input<Image> kEdgesIn{"edges", "edge map of the working image"};
constexpr graph::Output<Boxes> kBoxesOut{"boxes", "boxes in input pixels"};
constexpr graph::Output<DoorCandidates2D> kCandidatesOut{"candidates",
                                                         "door line pairs in input pixels"};
constexpr graph::Output<Segments2D> kSegmentsOut{"segments", "segments in input pixels"};
constexpr graph::Output<Image> kEdgesOut{"edges", "edge map at the input size"};

constexpr const char* kExample = R"(- id: to_input
  type: image.map_to_input
  inputs: {input: input.image, working: work.image, boxes: boxes.boxes,
           candidates: pairs.candidates}
)";

class MapToInput final : public graph::Node {
 public:
  explicit MapToInput(const graph::Params&) {}

  void process(graph::ProcessContext& ctx) override {
    const auto input = ctx.get(kInput);
    const auto working = ctx.get(kWorking);
    if (!input || input->mat.empty())
      throw graph::NodeError("input 'input' is empty (0 x 0 pixels): it gives the target size");
    if (!working || working->mat.empty())
      throw graph::NodeError("input 'working' is empty (0 x 0 pixels): it gives the source size");
    const cv::Size from = working->mat.size(), to = input->mat.size();

    Boxes boxes;
    if (const auto in = ctx.get(kBoxesIn)) {
      boxes.reserve(in->size());
      for (const Box& b : *in) boxes.push_back(map_box(b, from, to));
    }
    DoorCandidates2D candidates;
    if (const auto in = ctx.get(kCandidatesIn)) {
      candidates.reserve(in->size());
      for (const DoorCandidate2D& c : *in) {
        DoorCandidate2D mapped{.left = map_segment(c.left, from, to),
                               .right = map_segment(c.right, from, to),
                               .top = std::nullopt,
                               .score = c.score};
        if (c.top) mapped.top = map_segment(*c.top, from, to);
        candidates.push_back(mapped);
      }
    }
    Segments2D segments;
    if (const auto in = ctx.get(kSegmentsIn)) {
      segments.reserve(in->size());
      for (const Segment2D& s : *in) segments.push_back(map_segment(s, from, to));
    }
    ctx.emplace(kBoxesOut, std::move(boxes));
    ctx.emplace(kCandidatesOut, std::move(candidates));
    ctx.emplace(kSegmentsOut, std::move(segments));
    const auto edges = ctx.get(kEdgesIn);
    if (!edges || edges->mat.empty()) {
      ctx.emplace(kEdgesOut, Image{});
    } else if (edges->mat.size() != from) {
      throw graph::NodeError("input 'edges' is " + std::to_string(edges->mat.cols) + "x" +
                             std::to_string(edges->mat.rows) + ", the working image " +
                             std::to_string(from.width) + "x" + std::to_string(from.height));
    } else if (from == to) {
      ctx.set(kEdgesOut, edges);
    } else {
      // Nearest neighbour keeps a binary map binary; each edge pixel becomes a block.
      cv::Mat enlarged;
      cv::resize(edges->mat, enlarged, to, 0, 0, cv::INTER_NEAREST);
      ctx.emplace(kEdgesOut, Image{std::move(enlarged)});
    }
  }
};

}  // namespace

graph::NodeSpec map_to_input_spec() {
  return graph::SpecBuilder("image.map_to_input",
                            "Maps boxes, door pairs, segments and edges from the working image "
                            "back into the input image's pixels.")
      .input(kInput)
      .input(kWorking)
      .input(kBoxesIn, /*optional=*/true)
      .input(kCandidatesIn, /*optional=*/true)
      .input(kSegmentsIn, /*optional=*/true)
      .input(kEdgesIn, /*optional=*/true)
      .output(kBoxesOut)
      .output(kCandidatesOut)
      .output(kSegmentsOut)
      .output(kEdgesOut)
      .example(kExample)
      .make<MapToInput>();
}

}  // namespace lintel::image
