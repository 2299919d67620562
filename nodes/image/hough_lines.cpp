// Line segments from an edge map by the probabilistic Hough transform (DRC poster, section A:
// "probabilistic Hough transform is done to segment out lines from the edge image", then "get
// rid of lines that are not vertical and also lines that are really small"), cv::HoughLinesP.
// Departures: (1) minimum lengths may be given as a fraction of the image height as well as in
// pixels (the larger applies), so one setting serves any photo size; (2) near-horizontal
// segments are kept too, for the top edge the door_pairs node looks for (issue 5); (3)
// collinear fragments of one edge (broken by a handle, a hinge, occluders or Hough's max gap)
// are merged before the length test: the poster merges duplicate lines later, in 3D (section
// B); merging them in 2D already gives the pairing one long edge instead of several short ones;
// (4) the ends of vertical and horizontal segments are then extended along their line on the
// edge map (`extend`), since HoughLinesP cuts edges whose Canny trace wiggles by a pixel short;
// (5) `method: lsd` finds the segments with the LSD line segment detector on the smoothed
// image (input `image`) instead of cv::HoughLinesP on the edge map: HoughLinesP takes edge
// pixels in a pseudo-random order (a fixed seed inside OpenCV, so repeatable) and each line it
// accepts removes its pixels, so one changed edge pixel anywhere changes which segments come
// out everywhere; LSD's segments depend only on the pixels around them. On DoorDetect photos
// with sigma-1 noise 0.86 of LSD's vertical segments come back on the same line (0.58 with
// HoughLinesP; docs/image.md "Stable candidates").
// Inputs:  edges       Image       CV_8UC1 edge map (image.canny)
//          image       Image       the smoothed image the edges come from (optional; method lsd)
// Outputs: segments    Segments2D  every Hough segment, unmerged
//          vertical    Segments2D  near-vertical, merged, long enough; a = upper end
//          horizontal  Segments2D  near-horizontal, merged; a = left end
// Params:  method hough (or lsd), rho_px 1, theta_deg 1, votes 20, max_gap_px 5, min_length_px 15,
//          min_length_frac 0.03, vertical_tolerance_deg 10, min_vertical_length_px 20,
//          min_vertical_length_frac 0.2, horizontal_tolerance_deg 20, merge true,
//          merge_distance_px 3, merge_gap_frac 0.1, extend true
// Example:
//   - id: lines
//     type: image.hough_lines
//     params: {vertical_tolerance_deg: 10, min_vertical_length_frac: 0.2}
//     inputs: {edges: edges.edges}
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "graph/node.hpp"
#include "nodes/image/image_ops.hpp"

namespace lintel::image {
namespace {

// A group of fragments of one edge: cross = m * along + c fitted to their end points.
struct EdgeGroup {
  double sw = 0, ss = 0, sx = 0, sss = 0, ssx = 0;  // weighted sums over end points
  double m = 0, c = 0, s0 = 0, s1 = 0;

  void add(double s, double x, double w) {
    sw += w, ss += w * s, sx += w * x, sss += w * s * s, ssx += w * s * x;
  }
  void fit() {
    const double det = sw * sss - ss * ss;
    m = std::abs(det) > 1e-9 ? (sw * ssx - ss * sx) / det : 0.0;
    c = (sx - m * ss) / sw;
  }
  double cross_at(double s) const { return m * s + c; }
};

double angle_from_vertical_deg(const Segment2D& s) {
  const Eigen::Vector2d d = s.b - s.a;
  return std::atan2(std::abs(d.x()), std::abs(d.y())) * 180.0 / M_PI;
}

// Moves the ends of `s` outwards along its line while the edge map has edge pixels within
// 1 px of the line, bridging at most `max_gap` (2) px without any. HoughLinesP follows a line pixel
// by pixel, so an edge whose Canny trace wiggles between two columns comes out short or in
// fragments whose remainders have too few votes; this recovers the ends on the edge map itself.
Segment2D extend_on_edges(const cv::Mat& edges, Segment2D s, bool vertical, int max_gap) {
  const auto along = [vertical](const Eigen::Vector2d& p) { return vertical ? p.y() : p.x(); };
  const auto cross = [vertical](const Eigen::Vector2d& p) { return vertical ? p.x() : p.y(); };
  const double s0 = along(s.a), s1 = along(s.b);
  if (s1 - s0 < 1) return s;
  const double slope = (cross(s.b) - cross(s.a)) / (s1 - s0);
  const int limit = vertical ? edges.rows : edges.cols, width = vertical ? edges.cols : edges.rows;
  const auto hit = [&](int t) {
    const int x = static_cast<int>(std::lround(cross(s.a) + slope * (t - s0)));
    for (int dx = -1; dx <= 1; ++dx) {
      const int c = x + dx;
      if (c < 0 || c >= width) continue;
      if ((vertical ? edges.at<std::uint8_t>(t, c) : edges.at<std::uint8_t>(c, t)) != 0)
        return true;
    }
    return false;
  };
  const auto walk = [&](int from, int step) {
    int last = from, gap = 0;
    for (int t = from + step; t >= 0 && t < limit && gap <= max_gap; t += step) {
      if (hit(t))
        last = t, gap = 0;
      else
        ++gap;
    }
    return last;
  };
  const double new0 = walk(static_cast<int>(std::lround(s0)), -1);
  const double new1 = walk(static_cast<int>(std::lround(s1)), +1);
  const auto point = [&](double t) {
    const double x = cross(s.a) + slope * (t - s0);
    return vertical ? Eigen::Vector2d(x, t) : Eigen::Vector2d(t, x);
  };
  return {point(std::min(new0, s0)), point(std::max(new1, s1))};
}

}  // namespace

Segments2D merge_collinear(const Segments2D& segments, bool vertical, double distance_px,
                           double gap_px) {
  // Work in (along, cross) coordinates: (y, x) for vertical edges, (x, y) for horizontal.
  const auto along = [vertical](const Eigen::Vector2d& p) { return vertical ? p.y() : p.x(); };
  const auto cross = [vertical](const Eigen::Vector2d& p) { return vertical ? p.x() : p.y(); };
  Segments2D current = segments;
  for (int pass = 0; pass < 3; ++pass) {
    std::sort(current.begin(), current.end(),
              [](const Segment2D& l, const Segment2D& r) { return l.length() > r.length(); });
    std::vector<EdgeGroup> groups;
    for (const Segment2D& seg : current) {
      const double s0 = std::min(along(seg.a), along(seg.b)),
                   s1 = std::max(along(seg.a), along(seg.b));
      EdgeGroup* home = nullptr;
      for (EdgeGroup& g : groups) {
        const double gap = std::max(s0, g.s0) - std::min(s1, g.s1);  // < 0: they overlap
        if (gap > gap_px) continue;
        if (std::abs(g.cross_at(along(seg.a)) - cross(seg.a)) > distance_px) continue;
        if (std::abs(g.cross_at(along(seg.b)) - cross(seg.b)) > distance_px) continue;
        home = &g;
        break;
      }
      if (home == nullptr) {
        groups.emplace_back();
        home = &groups.back();
        home->s0 = s0, home->s1 = s1;
      }
      const double w = 0.5 * seg.length();
      home->add(along(seg.a), cross(seg.a), w);
      home->add(along(seg.b), cross(seg.b), w);
      home->s0 = std::min(home->s0, s0), home->s1 = std::max(home->s1, s1);
      home->fit();
    }
    Segments2D merged;
    merged.reserve(groups.size());
    for (const EdgeGroup& g : groups) {
      const Eigen::Vector2d p0 = vertical ? Eigen::Vector2d(g.cross_at(g.s0), g.s0)
                                          : Eigen::Vector2d(g.s0, g.cross_at(g.s0));
      const Eigen::Vector2d p1 = vertical ? Eigen::Vector2d(g.cross_at(g.s1), g.s1)
                                          : Eigen::Vector2d(g.s1, g.cross_at(g.s1));
      merged.push_back({p0, p1});  // smaller `along` first: a = upper (vertical) / left end
    }
    const bool stable = merged.size() == current.size();
    current = std::move(merged);
    if (stable) break;
  }
  return current;
}

namespace {

// Line segments of `grey` by the LSD line segment detector (cv::LineSegmentDetector, von Gioi
// et al.): regions of pixels with the same gradient orientation, grown from the strongest
// gradients first, each fitted by a rectangle and kept when it is unlikely to be chance. Each
// segment depends only on the pixels around it, and nothing is random.
std::vector<cv::Vec4i> lsd_segments(const cv::Mat& grey, double min_length) {
  const cv::Ptr<cv::LineSegmentDetector> detector =
      cv::createLineSegmentDetector(cv::LSD_REFINE_STD);
  std::vector<cv::Vec4f> found;
  detector->detect(grey, found);
  std::vector<cv::Vec4i> lines;
  lines.reserve(found.size());
  for (const cv::Vec4f& l : found) {
    if (std::hypot(l[2] - l[0], l[3] - l[1]) < min_length) continue;
    lines.emplace_back(static_cast<int>(std::lround(l[0])), static_cast<int>(std::lround(l[1])),
                       static_cast<int>(std::lround(l[2])), static_cast<int>(std::lround(l[3])));
  }
  return lines;
}

}  // namespace

HoughResult hough_lines(const cv::Mat& edges, const HoughParams& params, const cv::Mat& grey) {
  if (edges.empty())
    throw graph::NodeError("input 'edges' is empty (0 x 0 pixels): no edge map to search");
  if (edges.type() != CV_8UC1) {
    throw graph::NodeError("input 'edges' must be a CV_8UC1 edge map (image.canny), but it has " +
                           std::to_string(edges.channels()) + " channel(s) of depth code " +
                           std::to_string(edges.depth()));
  }
  const double height = edges.rows;
  const double min_length = std::max(params.min_length_px, params.min_length_frac * height);
  std::vector<cv::Vec4i> lines;
  if (params.method == LineMethod::Lsd) {
    if (grey.empty())
      throw graph::NodeError("method lsd needs input 'image' (the grey image the edges come from)");
    if (grey.size() != edges.size()) {
      throw graph::NodeError("input 'image' (" + std::to_string(grey.cols) + " x " +
                             std::to_string(grey.rows) + ") is not the size of 'edges' (" +
                             std::to_string(edges.cols) + " x " + std::to_string(edges.rows) + ")");
    }
    lines = lsd_segments(to_grey(grey, "image"), min_length);
  } else {
    cv::HoughLinesP(edges, lines, params.rho_px, params.theta_deg * M_PI / 180.0, params.votes,
                    min_length, params.max_gap_px);
  }
  HoughResult out;
  Segments2D vertical, horizontal;
  out.segments.reserve(lines.size());
  for (const cv::Vec4i& l : lines) {
    Segment2D s{Eigen::Vector2d(l[0], l[1]), Eigen::Vector2d(l[2], l[3])};
    out.segments.push_back(s);
    const double from_vertical = angle_from_vertical_deg(s);
    if (from_vertical <= params.vertical_tolerance_deg) {
      if (s.a.y() > s.b.y()) std::swap(s.a, s.b);
      vertical.push_back(s);
    } else if (90.0 - from_vertical <= params.horizontal_tolerance_deg) {
      if (s.a.x() > s.b.x()) std::swap(s.a, s.b);
      horizontal.push_back(s);
    }
  }
  const double gap_px = params.merge_gap_frac * height;
  if (params.merge) {
    vertical = merge_collinear(vertical, true, params.merge_distance_px, gap_px);
    horizontal = merge_collinear(horizontal, false, params.merge_distance_px, gap_px);
  }
  if (params.extend) {
    // A wiggling trace stays inside the 1 px corridor, so it needs no long gaps; short ones
    // keep the walk from running on along texture that happens to cross the line.
    const int max_gap = std::min(2, static_cast<int>(std::lround(params.max_gap_px)));
    for (Segment2D& s : vertical) s = extend_on_edges(edges, s, true, max_gap);
    for (Segment2D& s : horizontal) s = extend_on_edges(edges, s, false, max_gap);
  }
  const double min_vertical =
      std::max(params.min_vertical_length_px, params.min_vertical_length_frac * height);
  for (const Segment2D& s : vertical) {
    if (s.length() >= min_vertical) out.vertical.push_back(s);
  }
  out.horizontal = std::move(horizontal);
  return out;
}

namespace {

constexpr graph::Input<Image> kIn{"edges", "edge map, CV_8UC1 (image.canny)"};
constexpr graph::Input<Image> kGrey{"image",
                                    "the (smoothed) image the edges come from, for method lsd"};
constexpr graph::Output<Segments2D> kSegments{"segments", "every Hough segment, unmerged"};
constexpr graph::Output<Segments2D> kVertical{
    "vertical", "near-vertical segments, merged, at least the minimum length; a = upper end"};
constexpr graph::Output<Segments2D> kHorizontal{"horizontal",
                                                "near-horizontal segments, merged; a = left end"};

constexpr const char* kExample = R"(- id: lines
  type: image.hough_lines
  params: {vertical_tolerance_deg: 10, min_vertical_length_frac: 0.2}
  inputs: {edges: edges.edges}
)";

class HoughLines final : public graph::Node {
 public:
  explicit HoughLines(const graph::Params& p)
      : params_{.method = p.get_string("method") == "lsd" ? LineMethod::Lsd : LineMethod::Hough,
                .rho_px = p.get_double("rho_px"),
                .theta_deg = p.get_double("theta_deg"),
                .votes = static_cast<int>(p.get_int("votes")),
                .max_gap_px = p.get_double("max_gap_px"),
                .min_length_px = p.get_double("min_length_px"),
                .min_length_frac = p.get_double("min_length_frac"),
                .vertical_tolerance_deg = p.get_double("vertical_tolerance_deg"),
                .min_vertical_length_px = p.get_double("min_vertical_length_px"),
                .min_vertical_length_frac = p.get_double("min_vertical_length_frac"),
                .horizontal_tolerance_deg = p.get_double("horizontal_tolerance_deg"),
                .merge = p.get_bool("merge"),
                .merge_distance_px = p.get_double("merge_distance_px"),
                .merge_gap_frac = p.get_double("merge_gap_frac"),
                .extend = p.get_bool("extend")} {}

  void process(graph::ProcessContext& ctx) override {
    const auto in = ctx.get(kIn);
    if (!in) throw graph::NodeError("input 'edges' is missing");
    const auto grey = ctx.get(kGrey);
    HoughResult r = hough_lines(in->mat, params_, grey ? grey->mat : cv::Mat());
    ctx.emplace(kSegments, std::move(r.segments));
    ctx.emplace(kVertical, std::move(r.vertical));
    ctx.emplace(kHorizontal, std::move(r.horizontal));
  }

 private:
  HoughParams params_;
};

}  // namespace

graph::NodeSpec hough_lines_spec() {
  return graph::SpecBuilder(
             "image.hough_lines",
             "Probabilistic Hough segments, split into near-vertical and near-horizontal.")
      .input(kIn)
      .input(kGrey, /*optional=*/true)
      .output(kSegments)
      .output(kVertical)
      .output(kHorizontal)
      .param_enum("method", "hough", {"hough", "lsd"},
                  "hough: cv::HoughLinesP on the edge map (the poster's); lsd: the LSD line "
                  "segment detector on input `image` (local and deterministic)")
      .param_double("rho_px", 1, "px", 0.1, 100, "distance resolution of the accumulator")
      .param_double("theta_deg", 1, "deg", 0.05, 45, "angle resolution of the accumulator")
      .param_int("votes", 20, "edge pixels", 1, 100000, "accumulator threshold (cv::HoughLinesP)")
      .param_double("max_gap_px", 5, "px", 0, 1000, "largest gap bridged along one segment")
      .param_double("min_length_px", 15, "px", 0, 100000, "shortest segment Hough returns")
      .param_double("min_length_frac", 0.03, "", 0, 1,
                    "shortest segment as a fraction of the image height (the larger applies)")
      .param_double("vertical_tolerance_deg", 10, "deg", 0, 45,
                    "largest angle from the image vertical of a `vertical` segment")
      .param_double("min_vertical_length_px", 20, "px", 0, 100000,
                    "shortest `vertical` segment (after merging)")
      .param_double(
          "min_vertical_length_frac", 0.2, "", 0, 1,
          "shortest `vertical` segment as a fraction of the image height (the larger applies)")
      .param_double("horizontal_tolerance_deg", 20, "deg", 0, 45,
                    "largest angle from the image horizontal of a `horizontal` segment")
      .param_bool("merge", true, "merge collinear fragments of one edge")
      .param_double("merge_distance_px", 3, "px", 0, 100,
                    "fragments whose end points lie this close to one line are one edge")
      .param_double(
          "merge_gap_frac", 0.1, "", 0, 1,
          "largest gap along the edge between merged fragments, fraction of the image height")
      .param_bool("extend", true,
                  "move segment ends outwards along their line while the edge map has edge "
                  "pixels within 1 px (gaps up to 2 px)")
      .example(kExample)
      .make<HoughLines>();
}

}  // namespace lintel::image
