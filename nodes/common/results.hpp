// Detections in the results schema (docs/formats.md). Coordinates are in the base frame,
// or the world frame when odometry is given.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "graph/types.hpp"

namespace lintel {

struct Handle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();
  double score = 0;
};

struct Door {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
  double height = 0;
  std::vector<Eigen::Vector3d> corners;  // 4 corners, or empty when unknown
  std::string state = "closed";          // closed | ajar | open
  double angle_deg = 0;
  double score = 0;
  std::optional<Handle> handle;
};

struct Doorway {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  // on the floor
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();
  double width = 0;
  double score = 0;
};

struct Box {
  std::string class_name;  // door | handle
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // pixels
  double score = 0;
};

using Doors = std::vector<Door>;
using Doorways = std::vector<Doorway>;
using Handles = std::vector<Handle>;
using Boxes = std::vector<Box>;

}  // namespace lintel

LINTEL_DECLARE_PORT_TYPE(lintel::Doors);
LINTEL_DECLARE_PORT_TYPE(lintel::Doorways);
LINTEL_DECLARE_PORT_TYPE(lintel::Handles);
LINTEL_DECLARE_PORT_TYPE(lintel::Boxes);
