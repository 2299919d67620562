// Door edge pairs in 3D from 2D vertical edges and stereo points (DRC stereo poster, sections B
// and C): each vertical 2D edge -> the 3D points along it (edge_sampling.hpp: a thin band on
// each side, nearer side at depth edges) -> a 3D line by RANSAC (base frame), kept when
// near-vertical and long enough -> collinear duplicates merged -> pairs whose horizontal 3D
// distance is a door width (min_width_m - tol .. max_width_m + tol, the poster's "relaxation
// of 5 cm") and that overlap in height -> the door's diagonals must exist in 3D on the door
// plane -> normal = (inter-edge line) x (edge direction), facing the camera.
// Departures from the poster: the door is assumed to stand on the floor (z = 0 in the base
// frame) so the bottom corners are the edges at z = 0; its height comes from a horizontal
// segment joining the edge tops when one is given and found, else max(edge tops,
// nominal_height_m) (from 1 m in, a 62° vertical view does not see the top of a 2 m door);
// overlapping pairs (leaf and casing edges of one door) are reduced to the best-scoring one,
// narrower winning ties (the leaf inside its casing). Score = consistent diagonal fraction x
// mean edge coverage (the share of each edge's visible floor-to-top extent its 2D segments
// cover) x, when the image is given, mean edge contrast (grey strips inside vs outside the
// door, min(1, difference / contrast_ref)), so wood grain inside a leaf loses to its edges.
// Inputs:  vertical    Segments2D    near-vertical image edges (a = upper end)
//          horizontal  Segments2D    near-horizontal edges (optional; door tops)
//          image       Image         the left image (optional; edge contrast in the score)
//          disparity   Disparity     with points (stereo.disparity)
//          stereo      StereoCamera  left camera (known intrinsics, T_base_camera)
// Outputs: doors       Doors             base frame: corners (bottom-left, bottom-right,
//                                        top-right, top-left as seen), centre, normal, width,
//                                        height, score
//          candidates  DoorCandidates2D  the 2D edges of each door, index-aligned with doors
// Params:  see the spec below (band_px 4, inlier_m 0.01 at 1 m, min/max_width_m 0.8/1.0,
//          width_tolerance_m 0.05, min_diagonal_fraction 0.6, ...)
// Example:
//   - id: door_lines
//     type: stereo.door_lines
//     params: {min_width_m: 0.8, max_width_m: 1.0, width_tolerance_m: 0.05}
//     inputs: {vertical: hough.vertical, horizontal: hough.horizontal,
//              disparity: disparity.disparity, stereo: input.stereo}
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "graph/node.hpp"
#include "nodes/common/results.hpp"
#include "nodes/stereo/edge_sampling.hpp"
#include "nodes/stereo/stereo_geometry.hpp"

namespace lintel::stereo {
namespace {

constexpr graph::Input<Segments2D> kVertical{"vertical", "near-vertical image edges"};
constexpr graph::Input<Segments2D> kHorizontal{"horizontal", "near-horizontal edges (door tops)"};
constexpr graph::Input<Image> kImage{"image",
                                     "the left image (optional: edge contrast in the score)"};
constexpr graph::Input<Disparity> kDisparity{"disparity", "disparity with 3D points"};
constexpr graph::Input<StereoCamera> kStereo{"stereo",
                                             "rectified rig (left camera pose and intrinsics)"};
constexpr graph::Output<Doors> kDoors{"doors", "doors in the base frame"};
constexpr graph::Output<DoorCandidates2D> kCandidates{
    "candidates", "2D edges of each door, index-aligned with doors"};

constexpr const char* kExample = R"(- id: door_lines
  type: stereo.door_lines
  params: {min_width_m: 0.8, max_width_m: 1.0, width_tolerance_m: 0.05}
  inputs: {vertical: hough.vertical, horizontal: hough.horizontal,
           disparity: disparity.disparity, stereo: input.stereo}
)";

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

struct Edge {
  Line3D line;
  Segment2D segment;  // union of the merged 2D segments
  double mean_u = 0;
  double observed_px = 0;  // summed vertical extent of the merged 2D segments
};

struct Candidate {
  Door door;
  DoorCandidate2D box;
  double u_min = 0, u_max = 0;
};

Segment2D union_segment(const Segments2D& segments, const std::vector<int>& members) {
  Segment2D out = segments[members[0]];
  for (int i : members) {
    const Segment2D& s = segments[i];
    if (s.a.y() < out.a.y()) out.a = s.a;
    if (s.b.y() > out.b.y()) out.b = s.b;
  }
  return out;
}

class DoorLines final : public graph::Node {
 public:
  explicit DoorLines(const graph::Params& p)
      : sampling_{static_cast<int>(p.get_int("band_px")), static_cast<int>(p.get_int("gap_px")),
                  p.get_double("sample_step_px"), p.get_double("depth_step_m")},
        iterations_(static_cast<int>(p.get_int("ransac_iterations"))),
        inlier_m_(p.get_double("inlier_m")),
        min_inliers_(static_cast<int>(p.get_int("min_inliers"))),
        min_inlier_ratio_(p.get_double("min_inlier_ratio")),
        max_tilt_(p.get_double("max_tilt_deg") * kDegToRad),
        min_edge_length_m_(p.get_double("min_edge_length_m")),
        merge_angle_(p.get_double("merge_angle_deg") * kDegToRad),
        merge_distance_m_(p.get_double("merge_distance_m")),
        min_width_m_(p.get_double("min_width_m")),
        max_width_m_(p.get_double("max_width_m")),
        tolerance_m_(p.get_double("width_tolerance_m")),
        min_overlap_m_(p.get_double("min_overlap_m")),
        diagonal_samples_(static_cast<int>(p.get_int("diagonal_samples"))),
        diagonal_tolerance_m_(p.get_double("diagonal_tolerance_m")),
        min_diagonal_fraction_(p.get_double("min_diagonal_fraction")),
        nominal_height_m_(p.get_double("nominal_height_m")),
        top_max_gap_px_(p.get_double("top_max_gap_px")),
        contrast_strip_px_(static_cast<int>(p.get_int("contrast_strip_px"))),
        contrast_ref_(p.get_double("contrast_ref")) {
    if (min_width_m_ > max_width_m_)
      throw graph::NodeError("min_width_m (" + std::to_string(min_width_m_) +
                             ") must not exceed max_width_m (" + std::to_string(max_width_m_) +
                             ")");
  }

  void process(graph::ProcessContext& ctx) override {
    const auto vertical = ctx.get(kVertical);
    const auto horizontal = ctx.get(kHorizontal);
    const auto disparity = ctx.get(kDisparity);
    const auto image = ctx.get(kImage);
    const auto rig = ctx.get(kStereo);
    const cv::Mat& points = disparity->points;
    if (points.empty() || points.type() != CV_32FC3)
      throw graph::NodeError(
          "disparity has no 3D points (CV_32FC3); feed it from stereo.disparity, which reprojects");
    check_rig(*rig, points.cols, points.rows);
    cv::Mat grey;
    if (image && !image->mat.empty()) {
      if (image->mat.size() != points.size())
        throw graph::NodeError("image and disparity differ in size; feed the left image");
      grey = image->mat;
      if (grey.channels() == 3) cv::cvtColor(image->mat, grey, cv::COLOR_BGR2GRAY);
      if (grey.type() != CV_8UC1) throw graph::NodeError("image must be 8-bit grey or BGR");
    }

    const std::vector<Edge> edges = edge_lines(*vertical, points, rig->left);
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < edges.size(); ++i)
      for (std::size_t j = i + 1; j < edges.size(); ++j) {
        const bool i_left = edges[i].mean_u < edges[j].mean_u;
        auto candidate = pair(i_left ? edges[i] : edges[j], i_left ? edges[j] : edges[i],
                              horizontal.get(), points, grey, rig->left);
        if (candidate) candidates.push_back(std::move(*candidate));
      }
    Doors doors;
    DoorCandidates2D boxes;
    for (Candidate& c : suppress_overlaps(std::move(candidates))) {
      doors.push_back(std::move(c.door));
      boxes.push_back(std::move(c.box));
    }
    ctx.emplace(kDoors, std::move(doors));
    ctx.emplace(kCandidates, std::move(boxes));
  }

 private:
  std::vector<Edge> edge_lines(const Segments2D& segments, const cv::Mat& points,
                               const Camera& camera) const {
    std::vector<Line3D> lines;
    std::vector<int> segment_of_line;
    for (std::size_t s = 0; s < segments.size(); ++s) {
      Segment2D segment = segments[s];
      if (segment.a.y() > segment.b.y()) std::swap(segment.a, segment.b);
      const EdgeSamples samples = sample_edge(segment, points, camera, sampling_);
      if (samples.points_camera.empty()) continue;
      std::vector<Eigen::Vector3d> base;
      base.reserve(samples.points_camera.size());
      for (const auto& p : samples.points_camera) base.push_back(camera.T_base_camera * p);
      LineFitOptions options;
      options.iterations = iterations_;
      options.inlier_m = inlier_m_ * std::max(1.0, samples.median_depth * samples.median_depth);
      options.min_inliers = min_inliers_;
      options.min_inlier_ratio = min_inlier_ratio_;
      options.seed = static_cast<std::uint32_t>(s + 1);
      auto line = fit_line_ransac(base, options);
      if (!line || tilt_from_vertical(*line) > max_tilt_ || line->length() < min_edge_length_m_)
        continue;
      lines.push_back(std::move(*line));
      segment_of_line.push_back(static_cast<int>(s));
    }
    std::vector<std::vector<int>> members;
    std::vector<Line3D> merged = merge_collinear(lines, merge_angle_, merge_distance_m_, &members);
    std::vector<Edge> edges;
    for (std::size_t m = 0; m < merged.size(); ++m) {
      std::vector<int> segment_ids;
      Segments2D oriented;
      double u_sum = 0, observed_px = 0;
      for (int line_index : members[m]) {
        Segment2D s = segments[segment_of_line[line_index]];
        if (s.a.y() > s.b.y()) std::swap(s.a, s.b);
        u_sum += 0.5 * (s.a.x() + s.b.x());
        observed_px += s.b.y() - s.a.y();
        segment_ids.push_back(static_cast<int>(oriented.size()));
        oriented.push_back(s);
      }
      edges.push_back({std::move(merged[m]), union_segment(oriented, segment_ids),
                       u_sum / static_cast<double>(members[m].size()), observed_px});
    }
    return edges;
  }

  std::optional<Candidate> pair(const Edge& left, const Edge& right, const Segments2D* horizontal,
                                const cv::Mat& points, const cv::Mat& grey,
                                const Camera& camera) const {
    const double low = std::max(left.line.bottom().z(), right.line.bottom().z());
    const double high = std::min(left.line.top().z(), right.line.top().z());
    if (high - low < min_overlap_m_) return std::nullopt;
    const double mid = 0.5 * (low + high);
    const double width = horizontal_distance(left.line, right.line, mid);
    if (width < min_width_m_ - tolerance_m_ || width > max_width_m_ + tolerance_m_)
      return std::nullopt;

    const std::array<Eigen::Vector3d, 4> seen{left.line.at_height(low), right.line.at_height(low),
                                              right.line.at_height(high),
                                              left.line.at_height(high)};
    const DiagonalCheck diagonals =
        check_diagonals(seen, points, camera, diagonal_tolerance_m_, diagonal_samples_);
    if (diagonals.in_view * 2 < diagonals.samples || diagonals.fraction() < min_diagonal_fraction_)
      return std::nullopt;

    Candidate c;
    c.box.left = left.segment;
    c.box.right = right.segment;
    double height = std::max({left.line.top().z(), right.line.top().z(), nominal_height_m_});
    if (horizontal) {
      if (auto top = find_top(left.segment, right.segment, *horizontal)) {
        const Eigen::Vector3d origin = camera.T_base_camera.translation();
        auto z_at = [&](const Line3D& line, const Eigen::Vector2d& pixel) {
          const Eigen::Vector3d ray =
              camera.T_base_camera.linear() * back_project(camera, pixel, 1.0);
          return closest_point_to_ray(line, origin, ray).z();
        };
        const double top_z = 0.5 * (z_at(left.line, top->a) + z_at(right.line, top->b));
        if (top_z > high - 0.05) {
          c.box.top = top;
          height = top_z;
        }
      }
    }
    Door& door = c.door;
    door.corners = {left.line.at_height(0), right.line.at_height(0), right.line.at_height(height),
                    left.line.at_height(height)};
    door.center = Eigen::Vector3d::Zero();
    for (const auto& corner : door.corners) door.center += 0.25 * corner;
    const Eigen::Vector3d across = right.line.at_height(mid) - left.line.at_height(mid);
    const Eigen::Vector3d up = (left.line.direction + right.line.direction).normalized();
    door.normal = across.cross(up).normalized();
    if (door.normal.dot(camera.T_base_camera.translation() - door.center) < 0)
      door.normal = -door.normal;
    door.width = width;
    door.height = height;
    door.score = diagonals.fraction() * 0.5 *
                 (coverage(left, height, camera) + coverage(right, height, camera));
    if (!grey.empty())
      door.score *= 0.5 * (boundary(left.segment, grey, +1) + boundary(right.segment, grey, -1));
    c.box.score = door.score;
    c.u_min = std::min({left.segment.a.x(), left.segment.b.x()});
    c.u_max = std::max({right.segment.a.x(), right.segment.b.x()});
    return c;
  }

  // Share of the door edge's visible image extent (floor to top, clipped to the image rows)
  // that the 2D segments cover: a door edge runs the whole height, wood grain or a panel
  // moulding inside the leaf does not.
  static double coverage(const Edge& edge, double height, const Camera& camera) {
    const Eigen::Isometry3d T_camera_base = camera.T_base_camera.inverse();
    const auto bottom = project(camera, T_camera_base * edge.line.at_height(0));
    const auto top = project(camera, T_camera_base * edge.line.at_height(height));
    if (!bottom || !top) return 1.0;
    const double last_row = camera.height - 1.0;
    const double expected =
        std::abs(std::clamp(bottom->y(), 0.0, last_row) - std::clamp(top->y(), 0.0, last_row));
    return expected < 1 ? 1.0 : std::min(1.0, edge.observed_px / expected);
  }

  // Whether the edge bounds the leaf in the image: the mean grey level of a strip just inside
  // (towards the door's centre, `inward` = +1 for the left edge) against one just outside,
  // min(1, |difference| / contrast_ref). A leaf edge against its casing or wall scores 1; a
  // wood-grain or moulding line inside the leaf has the same surface on both sides.
  double boundary(const Segment2D& segment, const cv::Mat& grey, int inward) const {
    double inside = 0, outside = 0;
    int count = 0;
    const int steps = std::max(1, static_cast<int>(segment.length() / 2));
    for (int k = 0; k <= steps; ++k) {
      const Eigen::Vector2d p =
          segment.a + (segment.b - segment.a) * (static_cast<double>(k) / steps);
      const int u = static_cast<int>(std::lround(p.x())), v = static_cast<int>(std::lround(p.y()));
      if (v < 0 || v >= grey.rows) continue;
      const int near = 3, far = 3 + contrast_strip_px_;
      if (u - far < 0 || u + far >= grey.cols) continue;
      const auto* row = grey.ptr<std::uint8_t>(v);
      for (int o = near; o < far; ++o) {
        inside += row[u + inward * o];
        outside += row[u - inward * o];
      }
      ++count;
    }
    if (count == 0) return 1.0;  // strips leave the image: no evidence against the edge
    const double difference = std::abs(inside - outside) / (count * contrast_strip_px_);
    return std::min(1.0, difference / contrast_ref_);
  }

  // A horizontal segment joining the upper ends of both edges (poster, section A: doors have
  // parallel edges at the top); oriented left to right.
  std::optional<Segment2D> find_top(const Segment2D& left, const Segment2D& right,
                                    const Segments2D& horizontal) const {
    std::optional<Segment2D> best;
    double best_gap = 2 * top_max_gap_px_;
    for (Segment2D s : horizontal) {
      if (s.a.x() > s.b.x()) std::swap(s.a, s.b);
      if (s.a.x() > left.a.x() + top_max_gap_px_ || s.b.x() < right.a.x() - top_max_gap_px_)
        continue;
      const double dx = s.b.x() - s.a.x();
      if (dx < 1) continue;
      auto y_at = [&](double x) { return s.a.y() + (s.b.y() - s.a.y()) * (x - s.a.x()) / dx; };
      const double gap_left = std::abs(y_at(left.a.x()) - left.a.y());
      const double gap_right = std::abs(y_at(right.a.x()) - right.a.y());
      if (gap_left > top_max_gap_px_ || gap_right > top_max_gap_px_) continue;
      if (gap_left + gap_right < best_gap) {
        best_gap = gap_left + gap_right;
        best = Segment2D{{left.a.x(), y_at(left.a.x())}, {right.a.x(), y_at(right.a.x())}};
      }
    }
    return best;
  }

  // Pairs overlapping by more than half in the image are the same door (leaf, opening and
  // casing edges): keep the best score, the narrower on a near tie (within 0.05).
  static std::vector<Candidate> suppress_overlaps(std::vector<Candidate> candidates) {
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& a, const Candidate& b) { return a.door.score > b.door.score; });
    std::vector<Candidate> kept;
    for (Candidate& c : candidates) {
      bool absorbed = false;
      for (Candidate& k : kept) {
        const double overlap = std::min(c.u_max, k.u_max) - std::max(c.u_min, k.u_min);
        const double smaller = std::min(c.u_max - c.u_min, k.u_max - k.u_min);
        if (overlap <= 0.5 * smaller) continue;
        absorbed = true;
        if (k.door.score - c.door.score <= 0.05 && c.door.width < k.door.width) k = std::move(c);
        break;
      }
      if (!absorbed) kept.push_back(std::move(c));
    }
    std::sort(kept.begin(), kept.end(),
              [](const Candidate& a, const Candidate& b) { return a.u_min < b.u_min; });
    return kept;
  }

  EdgeSamplingOptions sampling_;
  int iterations_;
  double inlier_m_;
  int min_inliers_;
  double min_inlier_ratio_, max_tilt_, min_edge_length_m_, merge_angle_, merge_distance_m_;
  double min_width_m_, max_width_m_, tolerance_m_, min_overlap_m_;
  int diagonal_samples_;
  double diagonal_tolerance_m_, min_diagonal_fraction_, nominal_height_m_, top_max_gap_px_;
  int contrast_strip_px_;
  double contrast_ref_;
};

}  // namespace

graph::NodeSpec door_lines_spec() {
  return graph::SpecBuilder(
             "stereo.door_lines",
             "Vertical image edges + stereo points -> 3D door edge pairs (DRC poster B, C).")
      .input(kVertical)
      .input(kHorizontal, /*optional=*/true)
      .input(kImage, /*optional=*/true)
      .input(kDisparity)
      .input(kStereo)
      .output(kDoors)
      .output(kCandidates)
      .param_int("band_px", 4, "px", 1, 50, "width of the depth band read on each side of an edge")
      .param_int("gap_px", 1, "px", 0, 20, "pixels skipped next to the edge before the band")
      .param_double("sample_step_px", 2.0, "px", 0.5, 50, "spacing of samples along an edge")
      .param_double("depth_step_m", 0.05, "m", 0.0, 10,
                    "side depths differing by more make the edge a depth edge: nearer side only")
      .param_int("ransac_iterations", 100, "", 1, 100000, "RANSAC line hypotheses per edge")
      .param_double("inlier_m", 0.01, "m", 1e-4, 1,
                    "RANSAC point-to-line inlier distance at 1 m, scaled by depth² beyond 1 m "
                    "(stereo depth error grows with z²)")
      .param_int("min_inliers", 10, "", 2, 100000, "inliers a 3D edge line needs")
      .param_double("min_inlier_ratio", 0.5, "", 0, 1,
                    "share of an edge's samples that must be inliers")
      .param_double("max_tilt_deg", 15, "deg", 0, 90,
                    "largest angle between a 3D edge and the vertical")
      .param_double("min_edge_length_m", 0.3, "m", 0, 10,
                    "shortest 3D edge (extent of its inliers)")
      .param_double("merge_angle_deg", 5, "deg", 0, 90,
                    "collinear merge: largest angle between lines")
      .param_double("merge_distance_m", 0.03, "m", 0, 1,
                    "collinear merge: largest horizontal distance between the lines")
      .param_double("min_width_m", 0.8, "m", 0.1, 5, "narrowest door (before the tolerance)")
      .param_double("max_width_m", 1.0, "m", 0.1, 5, "widest door (before the tolerance)")
      .param_double("width_tolerance_m", 0.05, "m", 0, 1,
                    "relaxation of the width range (poster: 5 cm)")
      .param_double("min_overlap_m", 0.3, "m", 0, 5, "height over which both edges must be seen")
      .param_int("diagonal_samples", 20, "", 1, 1000, "samples along each door diagonal")
      .param_double("diagonal_tolerance_m", 0.03, "m", 1e-3, 1,
                    "a diagonal sample is on the door when its measured depth is within this at "
                    "1 m (scaled by depth² beyond)")
      .param_double("min_diagonal_fraction", 0.6, "", 0, 1,
                    "share of in-view diagonal samples that must be on the door plane")
      .param_double("nominal_height_m", 2.05, "m", 0, 5,
                    "door height used when its top edge is not seen (lower bound: the edges' top)")
      .param_double(
          "top_max_gap_px", 20, "px", 0, 500,
          "a horizontal segment is the door top when it passes this close to both edge tops")
      .param_int("contrast_strip_px", 8, "px", 1, 100,
                 "width of the grey strips compared inside and outside an edge (with `image`)")
      .param_double("contrast_ref", 20, "grey levels", 1, 255,
                    "strip mean difference at which an edge counts fully as the leaf's boundary")
      .example(kExample)
      .make<DoorLines>();
}

}  // namespace lintel::stereo
