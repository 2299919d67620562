// Internal to the door measurement (door_measurement.cpp, door_edges.cpp): the leaf plane with
// its in-plane axes, and the leaf-edge search of docs/fusion.md ("Measurement"). No PCL here.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "nodes/common/image_types.hpp"
#include "nodes/common/results.hpp"
#include "nodes/fusion/door_measurement.hpp"

namespace lintel::fusion {

// The leaf plane n.p + d = 0 (n unit, towards the camera) with an origin on it and in-plane
// axes: u to the right as seen from the camera, v up (n = u x v).
struct LeafPlane {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = -Eigen::Vector3d::UnitZ(), u = Eigen::Vector3d::UnitX(),
                  v = -Eigen::Vector3d::UnitY();
  double d = 0;

  double offset(const Eigen::Vector3d& p) const { return n.dot(p) + d; }  // > 0: in front
  Eigen::Vector2d in_plane(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d r = p - origin;
    return {r.dot(u), r.dot(v)};
  }
  Eigen::Vector3d at(double s, double t) const { return origin + s * u + t * v; }
  // Where the ray through pixel (x, y) meets the plane; nullopt when (nearly) parallel or behind.
  std::optional<Eigen::Vector3d> ray_hit(const Camera& camera, double x, double y) const;
};

enum class BoxSide { kLeft, kRight, kTop, kBottom };

// The image position (a column for left/right, a row for top/bottom, pixel-centre convention)
// of the leaf's edge near `side` of `box`: scanning outwards from inside the box, the first
// column (row) whose median offset from the plane, over the middle 60% of the box's rows
// (columns), differs by more than params.edge_step from that of the line the scan started on,
// or that has almost no depth. Nullopt when the scan leaves the search window or the image
// without such a step, or starts off the leaf.
std::optional<double> find_leaf_edge(const Depth& depth, const Camera& camera,
                                     const LeafPlane& plane, const Box& box, BoxSide side,
                                     const MeasurementParams& params);

// The handle centre: the per-axis median of the points in `handle_box` standing
// handle_min_offset (at least handle_sigmas axial noise sigmas) .. handle_max_offset in front of
// the plane. Nullopt with fewer than handle_min_points such points.
std::optional<Eigen::Vector3d> handle_centre(const Depth& depth, const Camera& camera,
                                             const LeafPlane& plane, const Box& handle_box,
                                             const MeasurementParams& params);

}  // namespace lintel::fusion
