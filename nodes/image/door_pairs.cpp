// Door candidates from pairs of near-vertical image edges (DRC poster, section A: "separate
// out pairs of lines that have a minimum threshold pixel distance between them. These line
// pairs are probably doors"; issue 5: "also find the top horizontal edge joining a pair").
// A pair is two vertical edges at least max(min_gap_px, min_gap_frac x width) apart whose
// y ranges overlap by min_overlap_frac of the shorter one and whose bounding box has a
// door's aspect (min_aspect..max_aspect, width / height). The top edge: near-horizontal
// segments whose ends lie within top_tolerance_frac x door height of both edges' upper ends
// and which together span min_top_coverage of the gap.
// Departures: the poster keeps every pair for the 3D stage; to score the 2D stage alone this
// node ranks them. score in [0, 1] = 0.3 edge coverage (edge lengths / 2 box heights) + 0.15
// balance (shorter / longer edge) + 0.2 top-edge coverage (0 without one) + 0.15 aspect
// (Gaussian in log(aspect / door_aspect), sigma 0.5) + 0.2 size (box height / half the image
// height, capped at 1: at the poster's 0.3-2 m range a 2 m door fills most of the view).
// Then non-maximum suppression (IoU > nms_iou), min_score and max_candidates.
// Stability (departure, docs/image.md "Stable candidates"): in clutter dozens of pairs score
// within a few hundredths of each other, and which is the maximum flips with any change of
// the pixels. With fuse_iou < 1 each kept candidate is the weighted mean of the pairs
// overlapping it more than fuse_iou (weight: overlap above fuse_iou times score above
// min_score, both rising from 0, so a pair entering the group moves the mean continuously);
// with rank_by_support pairs are ranked by the summed weight of their group, not by their own
// score. The poster merges duplicate line pairs in 3D (section B, "club the door line pairs
// that are the same"); this is the 2D counterpart.
// Inputs:  vertical    Segments2D  near-vertical edges, a = upper end (image.hough_lines)
//          horizontal  Segments2D  near-horizontal edges (optional: no top edges)
//          image       Image       the image the edges come from (optional, for its size;
//                                  without it the size is taken from the segments' extent)
// Outputs: candidates  DoorCandidates2D  best first, left/right ordered
//          boxes       Boxes             class "door", xyxy in pixels, score in [0, 1]
// Params:  min_gap_px 20, min_gap_frac 0.08, min_overlap_frac 0.5, min_aspect 0.15,
//          max_aspect 1.2, door_aspect 0.45, top_tolerance_frac 0.06, min_top_coverage 0.5,
//          nms_iou 0.4, min_score 0.5, max_candidates 3, fuse_iou 1 (off), rank_by_support false
// Example:
//   - id: pairs
//     type: image.door_pairs
//     params: {min_gap_frac: 0.08, max_candidates: 3}
//     inputs: {vertical: lines.vertical, horizontal: lines.horizontal, image: input.image}
#include <algorithm>
#include <cmath>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {
namespace {

double x_mid(const Segment2D& s) {
  return 0.5 * (s.a.x() + s.b.x());
}

// y of a near-horizontal segment's line at x.
double y_at(const Segment2D& s, double x) {
  const double dx = s.b.x() - s.a.x();
  return std::abs(dx) < 1e-9 ? s.a.y() : s.a.y() + (x - s.a.x()) * (s.b.y() - s.a.y()) / dx;
}

struct Scored {
  DoorCandidate2D candidate;
  Box box;
};

// The top edge joining left and right, or nullopt: the horizontal segments whose line passes
// within `tol` of both upper ends, and how much of the gap they span together.
std::optional<Segment2D> top_edge(const Segment2D& left, const Segment2D& right,
                                  const Segments2D& horizontal, double tol, double min_coverage,
                                  double& coverage) {
  const double xl = left.a.x(), xr = right.a.x(), span = xr - xl;
  std::vector<std::pair<double, double>> covered;
  double wy_l = 0, wy_r = 0, w = 0;
  for (const Segment2D& h : horizontal) {
    const double lo = std::max(xl, h.a.x()), hi = std::min(xr, h.b.x());
    if (hi <= lo) continue;
    const double yl = y_at(h, xl), yr = y_at(h, xr);
    if (std::abs(yl - left.a.y()) > tol || std::abs(yr - right.a.y()) > tol) continue;
    covered.emplace_back(lo, hi);
    const double len = h.length();
    wy_l += len * yl, wy_r += len * yr, w += len;
  }
  if (covered.empty()) return std::nullopt;
  std::sort(covered.begin(), covered.end());
  double total = 0, end = xl;
  for (const auto& [lo, hi] : covered) {
    if (hi <= end) continue;
    total += hi - std::max(lo, end);
    end = hi;
  }
  coverage = total / span;
  if (coverage < min_coverage) return std::nullopt;
  return Segment2D{Eigen::Vector2d(xl, wy_l / w), Eigen::Vector2d(xr, wy_r / w)};
}

// How much pair `j` speaks for the door of pair `i`: 0 below fuse_iou overlap, rising to 1
// for the same box, times j's score above min_score (0 at min_score), so a pair entering or
// leaving the neighbourhood (a segment a pixel longer, a score crossing min_score) changes
// sums and means over it continuously, from weight 0.
double weight(const Scored& i, const Scored& j, const DoorPairParams& params) {
  const double overlap = iou(i.box, j.box);
  if (overlap <= params.fuse_iou) return 0.0;
  const double quality = (j.candidate.score - params.min_score) / (1.0 - params.min_score);
  return (overlap - params.fuse_iou) / (1.0 - params.fuse_iou) * std::max(0.0, quality);
}

// The candidate `head` as the weighted mean of the pairs that describe the same door.
Scored consensus(const Scored& head, const std::vector<Scored>& scored,
                 const DoorPairParams& params) {
  double w_sum = 0, score = 0;
  Eigen::Vector2d la(0, 0), lb(0, 0), ra(0, 0), rb(0, 0);
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  for (const Scored& s : scored) {
    const double w = weight(head, s, params);
    if (w <= 0) continue;
    w_sum += w, score += w * s.candidate.score;
    la += w * s.candidate.left.a, lb += w * s.candidate.left.b;
    ra += w * s.candidate.right.a, rb += w * s.candidate.right.b;
    x0 += w * s.box.x0, y0 += w * s.box.y0, x1 += w * s.box.x1, y1 += w * s.box.y1;
  }
  if (w_sum <= 0) return head;
  Scored out = head;
  out.candidate.left = {la / w_sum, lb / w_sum};
  out.candidate.right = {ra / w_sum, rb / w_sum};
  out.candidate.score = out.box.score = score / w_sum;
  out.box.x0 = x0 / w_sum, out.box.y0 = y0 / w_sum, out.box.x1 = x1 / w_sum,
  out.box.y1 = y1 / w_sum;
  return out;
}

}  // namespace

DoorPairResult door_pairs(const Segments2D& vertical, const Segments2D& horizontal, int width,
                          int height, const DoorPairParams& params) {
  DoorPairResult out;
  if (width <= 0 || height <= 0) return out;
  Segments2D edges = vertical;
  for (Segment2D& s : edges) {
    if (s.a.y() > s.b.y()) std::swap(s.a, s.b);  // a = upper end, whoever made them
  }
  std::sort(edges.begin(), edges.end(),
            [](const Segment2D& l, const Segment2D& r) { return x_mid(l) < x_mid(r); });
  const double min_gap = std::max(params.min_gap_px, params.min_gap_frac * width);
  std::vector<Scored> scored;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Segment2D& l = edges[i];
      const Segment2D& r = edges[j];
      if (x_mid(r) - x_mid(l) < min_gap) continue;
      const double len_l = l.b.y() - l.a.y(), len_r = r.b.y() - r.a.y();
      const double overlap = std::min(l.b.y(), r.b.y()) - std::max(l.a.y(), r.a.y());
      if (overlap < params.min_overlap_frac * std::min(len_l, len_r)) continue;
      double y0 = std::min(l.a.y(), r.a.y());
      const double y1 = std::max(l.b.y(), r.b.y());
      const double x0 = std::min(l.a.x(), l.b.x()), x1 = std::max(r.a.x(), r.b.x());
      const double h = y1 - y0, aspect = (x1 - x0) / h;
      if (h <= 0 || aspect < params.min_aspect || aspect > params.max_aspect) continue;
      double top_coverage = 0;
      const double tol = std::max(3.0, params.top_tolerance_frac * h);
      std::optional<Segment2D> top =
          top_edge(l, r, horizontal, tol, params.min_top_coverage, top_coverage);
      // The top edge is where the door ends: the side edges often run on above it (frame,
      // wall corners, texture the Hough ends were extended along).
      if (top) y0 = std::min(top->a.y(), top->b.y());
      const double box_h = y1 - y0;
      const double coverage = std::min(1.0, (len_l + len_r) / (2.0 * box_h));
      const double balance = std::min(len_l, len_r) / std::max(len_l, len_r);
      const double log_aspect = std::log(((x1 - x0) / box_h) / params.door_aspect) / 0.5;
      const double aspect_score = std::exp(-0.5 * log_aspect * log_aspect);
      const double size = std::min(1.0, box_h / (0.5 * height));
      const double score = 0.3 * coverage + 0.15 * balance +
                           0.2 * (top ? std::min(1.0, top_coverage) : 0.0) + 0.15 * aspect_score +
                           0.2 * size;
      if (score < params.min_score) continue;
      Box box{.class_name = "door",
              .x0 = std::clamp(x0, 0.0, static_cast<double>(width)),
              .y0 = std::clamp(y0, 0.0, static_cast<double>(height)),
              .x1 = std::clamp(x1, 0.0, static_cast<double>(width)),
              .y1 = std::clamp(y1, 0.0, static_cast<double>(height)),
              .score = score};
      scored.push_back({DoorCandidate2D{.left = l, .right = r, .top = top, .score = score}, box});
    }
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
    return a.candidate.score > b.candidate.score;
  });
  // Rank by support (the summed weight of the pairs describing the same door: a door is seen
  // as many near-identical pairs, leaf, frame and trim edges, and their sum moves less than
  // any one score), or by the own score.
  std::vector<double> support(scored.size(), 0.0);
  if (params.fuse_iou < 1 && params.rank_by_support) {
    for (std::size_t i = 0; i < scored.size(); ++i) {
      for (std::size_t j = 0; j < scored.size(); ++j)
        support[i] += weight(scored[i], scored[j], params);
    }
  } else {
    for (std::size_t i = 0; i < scored.size(); ++i) support[i] = scored[i].candidate.score;
  }
  std::vector<std::size_t> order(scored.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return support[a] > support[b]; });
  std::vector<const Scored*> heads;
  for (const std::size_t i : order) {
    const Scored& s = scored[i];
    if (static_cast<int>(heads.size()) >= params.max_candidates) break;
    const bool suppressed = std::any_of(heads.begin(), heads.end(), [&](const Scored* kept) {
      return iou(kept->box, s.box) > params.nms_iou;
    });
    if (!suppressed) heads.push_back(&s);
  }
  for (const Scored* head : heads) {
    const Scored fused = params.fuse_iou < 1 ? consensus(*head, scored, params) : *head;
    out.candidates.push_back(fused.candidate);
    out.boxes.push_back(fused.box);
  }
  return out;
}

namespace {

constexpr graph::Input<Segments2D> kVertical{
    "vertical", "near-vertical edges, a = upper end (image.hough_lines)"};
constexpr graph::Input<Segments2D> kHorizontal{
    "horizontal", "near-horizontal edges, for the top edge (optional)"};
constexpr graph::Input<Image> kImage{"image",
                                     "the image the edges come from, for its size (optional)"};
constexpr graph::Output<DoorCandidates2D> kCandidates{
    "candidates", "door candidates, best first, left/right ordered"};
constexpr graph::Output<Boxes> kBoxes{"boxes",
                                      "one box per candidate: class door, pixels, score 0..1"};

constexpr const char* kExample = R"(- id: pairs
  type: image.door_pairs
  params: {min_gap_frac: 0.08, max_candidates: 3}
  inputs: {vertical: lines.vertical, horizontal: lines.horizontal, image: input.image}
)";

class DoorPairs final : public graph::Node {
 public:
  explicit DoorPairs(const graph::Params& p)
      : params_{.min_gap_px = p.get_double("min_gap_px"),
                .min_gap_frac = p.get_double("min_gap_frac"),
                .min_overlap_frac = p.get_double("min_overlap_frac"),
                .min_aspect = p.get_double("min_aspect"),
                .max_aspect = p.get_double("max_aspect"),
                .door_aspect = p.get_double("door_aspect"),
                .top_tolerance_frac = p.get_double("top_tolerance_frac"),
                .min_top_coverage = p.get_double("min_top_coverage"),
                .nms_iou = p.get_double("nms_iou"),
                .min_score = p.get_double("min_score"),
                .max_candidates = static_cast<int>(p.get_int("max_candidates")),
                .fuse_iou = p.get_double("fuse_iou"),
                .rank_by_support = p.get_bool("rank_by_support")} {
    if (params_.min_aspect > params_.max_aspect)
      throw graph::NodeError("min_aspect must not exceed max_aspect");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto vertical = ctx.get(kVertical);
    if (!vertical) throw graph::NodeError("input 'vertical' is missing");
    const auto horizontal = ctx.get(kHorizontal);
    const Segments2D none;
    int width = 0, height = 0;
    if (const auto image = ctx.get(kImage)) {
      if (image->mat.empty())
        throw graph::NodeError("input 'image' is empty (0 x 0 pixels): it gives the image size");
      width = image->mat.cols, height = image->mat.rows;
    } else {
      for (const Segments2D* list : {vertical.get(), horizontal.get()}) {
        for (const Segment2D& s : list ? *list : none) {
          width = std::max(width, static_cast<int>(std::ceil(std::max(s.a.x(), s.b.x()))) + 1);
          height = std::max(height, static_cast<int>(std::ceil(std::max(s.a.y(), s.b.y()))) + 1);
        }
      }
    }
    DoorPairResult r =
        door_pairs(*vertical, horizontal ? *horizontal : none, width, height, params_);
    ctx.emplace(kCandidates, std::move(r.candidates));
    ctx.emplace(kBoxes, std::move(r.boxes));
  }

 private:
  DoorPairParams params_;
};

}  // namespace

graph::NodeSpec door_pairs_spec() {
  return graph::SpecBuilder(
             "image.door_pairs",
             "Door candidates and boxes from pairs of vertical edges and a top edge.")
      .input(kVertical)
      .input(kHorizontal, /*optional=*/true)
      .input(kImage, /*optional=*/true)
      .output(kCandidates)
      .output(kBoxes)
      .param_double("min_gap_px", 20, "px", 0, 100000,
                    "least horizontal distance between the edges")
      .param_double("min_gap_frac", 0.08, "", 0, 1,
                    "least distance as a fraction of the image width (the larger applies)")
      .param_double("min_overlap_frac", 0.5, "", 0, 1,
                    "least y overlap of the two edges, fraction of the shorter one")
      .param_double("min_aspect", 0.15, "", 0.01, 10, "least box width / height")
      .param_double("max_aspect", 1.2, "", 0.01, 10, "largest box width / height")
      .param_double("door_aspect", 0.45, "", 0.05, 5,
                    "most likely width / height (0.9 x 2.0 m door seen straight on)")
      .param_double("top_tolerance_frac", 0.06, "", 0, 1,
                    "top edge within this fraction of the door height of both upper ends")
      .param_double("min_top_coverage", 0.5, "", 0, 1,
                    "horizontal segments must span this fraction of the gap to count as the top")
      .param_double("nms_iou", 0.4, "", 0, 1,
                    "a candidate overlapping a better one more is dropped")
      .param_double("min_score", 0.5, "", 0, 1, "candidates scoring less are dropped")
      .param_int("max_candidates", 3, "", 0, 1000, "most candidates kept per image")
      .param_double("fuse_iou", 1, "", 0, 1,
                    "pairs overlapping a kept candidate more than this are averaged into it "
                    "(1: no averaging)")
      .param_bool("rank_by_support", false,
                  "rank pairs by the summed weight of the pairs "
                  "describing the same door, not by their own score")
      .example(kExample)
      .make<DoorPairs>();
}

}  // namespace lintel::image
