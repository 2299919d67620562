// The leaf-edge search and the handle centre of the door measurement (docs/fusion.md,
// "Measurement"). A closed leaf shares its plane with the wall to within a few centimetres
// (thesis 3.9.2: ~12 cm size error), so the extent of the plane's points says little; the
// leaf's edges are where the depth leaves the leaf plane: the casing standing proud, the wall
// face in front of an inset leaf, the gap, the floor. The search runs on the full-resolution
// depth, one median per image column (row), which keeps a 1.5 cm step visible under the
// centimetre-level noise of a single pixel at 3 m.
#include <algorithm>
#include <cmath>
#include <vector>

#include "nodes/fusion/door_plane.hpp"

namespace lintel::fusion {
namespace {

// Depth at (x, y) in metres, or 0 when there is no usable return.
float depth_at(const Depth& depth, int x, int y, const MeasurementParams& params) {
  const float z = depth.metres.at<float>(y, x);
  if (!std::isfinite(z) || z < params.min_depth || z > params.max_depth) return 0.0f;
  return z;
}

double median(std::vector<double>& values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// The median offset from the plane of the image line (a column when `vertical`, else a row) at
// `index`, sampled between `from` and `to` (the other coordinate); nullopt when the line is
// mostly holes (the dark gap, a window, out of range), which is not leaf either.
std::optional<double> line_offset(const Depth& depth, const Camera& camera, const LeafPlane& plane,
                                  bool vertical, int index, int from, int to,
                                  const MeasurementParams& params, std::vector<double>& scratch) {
  scratch.clear();
  const int count = to - from + 1;
  const int step = std::max(1, count / 120);
  int samples = 0;
  for (int k = from; k <= to; k += step) {
    ++samples;
    const int x = vertical ? index : k, y = vertical ? k : index;
    const float z = depth_at(depth, x, y, params);
    if (z <= 0.0f) continue;
    scratch.push_back(plane.offset(back_project(camera, {x, y}, z)));
  }
  if (samples == 0 || static_cast<double>(scratch.size()) < 0.3 * samples) return std::nullopt;
  return median(scratch);
}

}  // namespace

std::optional<Eigen::Vector3d> LeafPlane::ray_hit(const Camera& camera, double x, double y) const {
  const Eigen::Vector3d dir((x - camera.cx) / camera.fx, (y - camera.cy) / camera.fy, 1.0);
  const double denom = n.dot(dir);
  if (std::abs(denom) < 1e-6) return std::nullopt;
  const double t = -d / denom;
  if (t <= 0) return std::nullopt;
  return t * dir;
}

std::optional<double> find_leaf_edge(const Depth& depth, const Camera& camera,
                                     const LeafPlane& plane, const Box& box, BoxSide side,
                                     const MeasurementParams& params) {
  const int width = depth.metres.cols, height = depth.metres.rows;
  const bool vertical = side == BoxSide::kLeft || side == BoxSide::kRight;  // scan over columns
  const double extent = vertical ? box.x1 - box.x0 : box.y1 - box.y0;
  const double across = vertical ? box.y1 - box.y0 : box.x1 - box.x0;
  if (extent < 4 || across < 4) return std::nullopt;
  const double window = std::max(3.0, params.edge_search * extent);
  // The other coordinate: the middle 60% of the box, so the corners, the floor and the lintel
  // do not enter a side's median.
  const double lo = (vertical ? box.y0 : box.x0) + 0.2 * across;
  const double hi = (vertical ? box.y1 : box.x1) - 0.2 * across;
  const int limit = vertical ? height : width;
  const int from = std::clamp(static_cast<int>(std::ceil(lo)), 0, limit - 1);
  const int to = std::clamp(static_cast<int>(std::floor(hi)) - 1, 0, limit - 1);
  if (to < from) return std::nullopt;

  // Box coordinates are pixel boundaries: the side at x0 lies between columns x0 - 1 and x0.
  const double edge = side == BoxSide::kLeft    ? box.x0
                      : side == BoxSide::kRight ? box.x1
                      : side == BoxSide::kTop   ? box.y0
                                                : box.y1;
  const int outward = side == BoxSide::kLeft || side == BoxSide::kTop ? -1 : 1;
  const double mid = vertical ? 0.5 * (box.x0 + box.x1) : 0.5 * (box.y0 + box.y1);
  const int size = vertical ? width : height;
  // Start inside the box, but not past its middle.
  double start = edge - outward * window;
  if (outward < 0)
    start = std::min(start, mid);
  else
    start = std::max(start, mid);
  int index = static_cast<int>(std::lround(start));
  const int stop = static_cast<int>(std::lround(edge + outward * window));
  if (index < 0 || index >= size) return std::nullopt;
  std::vector<double> scratch;
  // The step is measured against the leaf line where the scan starts, not against the plane
  // itself: a plane tilted by half a degree (a few floor voxels in the fit) is 1 cm off at the
  // far end of a 2 m leaf, but only a few millimetres across the search window.
  const std::optional<double> reference =
      line_offset(depth, camera, plane, vertical, index, from, to, params, scratch);
  if (!reference || std::abs(*reference) > 2 * params.edge_step) return std::nullopt;
  while (true) {
    const int next = index + outward;
    if (next < 0 || next >= size) return std::nullopt;     // the leaf runs out of the image
    if ((next - stop) * outward > 0) return std::nullopt;  // no step within the window
    const std::optional<double> offset =
        line_offset(depth, camera, plane, vertical, next, from, to, params, scratch);
    if (!offset || std::abs(*offset - *reference) > params.edge_step)
      return index + 0.5 * outward;  // between the last leaf line and the first one off it
    index = next;
  }
}

std::optional<Eigen::Vector3d> handle_centre(const Depth& depth, const Camera& camera,
                                             const LeafPlane& plane, const Box& handle_box,
                                             const MeasurementParams& params) {
  const int width = depth.metres.cols, height = depth.metres.rows;
  const int x0 = std::clamp(static_cast<int>(std::floor(handle_box.x0)), 0, width);
  const int x1 = std::clamp(static_cast<int>(std::ceil(handle_box.x1)), 0, width);
  const int y0 = std::clamp(static_cast<int>(std::floor(handle_box.y0)), 0, height);
  const int y1 = std::clamp(static_cast<int>(std::ceil(handle_box.y1)), 0, height);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> offsets;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const float z = depth_at(depth, x, y, params);
      if (z <= 0.0f) continue;
      const Eigen::Vector3d p = back_project(camera, {x, y}, z);
      const double off = plane.offset(p);
      const double sigma = params.axial_sigma_a + params.axial_sigma_b *
                                                      (z - params.axial_sigma_z0) *
                                                      (z - params.axial_sigma_z0);
      if (off < std::max(params.handle_min_offset, params.handle_sigmas * sigma) ||
          off > params.handle_max_offset)
        continue;
      points.push_back(p);
      offsets.push_back(off);
    }
  if (static_cast<int>(points.size()) < std::max(1, params.handle_min_points)) return std::nullopt;
  // The part a gripper closes on is the handle's front (a lever's bar, a knob's ball), not its
  // rose or neck, which an oblique view sees more of: only the points within handle_front_band
  // of the front (the 90th percentile of the offsets, so that a few noisy returns do not set it)
  // count.
  std::vector<double> sorted = offsets;
  const std::size_t k = (sorted.size() * 9) / 10;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
  const double front = sorted[k];
  std::vector<double> xs, ys, zs;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (offsets[i] < front - params.handle_front_band) continue;
    xs.push_back(points[i].x());
    ys.push_back(points[i].y());
    zs.push_back(points[i].z());
  }
  return Eigen::Vector3d(median(xs), median(ys), median(zs));
}

}  // namespace lintel::fusion
