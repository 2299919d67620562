// From a PCL cloud (base frame) to the arrays doorway_detector.hpp works on. PCL-free header:
// the clouds are forward-declared in nodes/common/types.hpp.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "nodes/common/types.hpp"

namespace lintel::doorway {

// Finite points with min_height_m <= z (floor points never belong to a wall or an opening),
// and the indices (ascending, into `points`) of the wall-fit subsample: every stride-th row
// and column of an organised cloud, every stride²-th point of an unorganised one.
struct DetectionPoints {
  std::vector<Eigen::Vector3f> points;
  std::vector<int> fit_points;
};

DetectionPoints collect_points(const CloudXYZ& cloud, double min_height_m, int stride);
DetectionPoints collect_points(const CloudXYZI& cloud, double min_height_m, int stride);
DetectionPoints collect_points(const CloudXYZRGB& cloud, double min_height_m, int stride);

}  // namespace lintel::doorway
