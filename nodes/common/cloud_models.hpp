// Geometric models that the generic cloud nodes (nodes/cloud/) produce: sample-consensus
// planes and lines, clusters, hull polygons and PCA oriented boxes. Index lists refer to the
// cloud the producing node was given (see each node's header comment), so a model and the
// cloud it came from can travel side by side. Coordinates are in that cloud's frame.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "graph/types.hpp"

namespace lintel {

// Plane n.p + d = 0, coefficients (n_x, n_y, n_z, d) with |n| = 1. The normal points towards
// the origin of the cloud's frame (d > 0); for planes within the inlier distance of the
// origin it points along the node's axis. inliers index the input cloud; rms_m is the RMS
// point-to-plane distance of the inliers.
struct Plane {
  Eigen::Vector4d coefficients = Eigen::Vector4d(0, 0, 1, 0);
  std::vector<int> inliers;
  double rms_m = 0;
};
using Planes = std::vector<Plane>;

// Line p(t) = point + t * direction, |direction| = 1; inliers index the input cloud.
struct Line {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  std::vector<int> inliers;
  double rms_m = 0;
};
using Lines = std::vector<Line>;

// Groups of point indices, largest group first, each sorted ascending.
struct Clusters {
  std::vector<std::vector<int>> indices;
};

// Closed polygon (last vertex connects to the first), vertices in order around the boundary.
struct Polygon {
  std::vector<Eigen::Vector3d> vertices;
  double area_m2 = 0;
};

// Box centred at center whose axes are the columns of rotation (right-handed, major axis
// first); extents are the full side lengths along those axes.
struct OrientedBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();
  int point_count = 0;
};
using OrientedBoxes = std::vector<OrientedBox>;

}  // namespace lintel

LINTEL_DECLARE_PORT_TYPE(lintel::Planes);
LINTEL_DECLARE_PORT_TYPE(lintel::Lines);
LINTEL_DECLARE_PORT_TYPE(lintel::Clusters);
LINTEL_DECLARE_PORT_TYPE(lintel::Polygon);
LINTEL_DECLARE_PORT_TYPE(lintel::OrientedBoxes);
