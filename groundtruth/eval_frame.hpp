// One ground-truth frame paired with its results line, as the metrics see it: the results
// are already in the world frame, and the viewpoint is the main sensor's true position.
#pragma once

#include <Eigen/Core>
#include <string>

#include "groundtruth/predictions.hpp"
#include "groundtruth/truth.hpp"

namespace lintel::groundtruth {

struct EvalFrame {
  const TruthFrame* truth = nullptr;
  const PredictedFrame* results = nullptr;  // world frame; failed frames have empty arrays
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  // main sensor origin, world
  std::string sensor;  // the sensor `viewpoint` is of; empty: none posed (the base origin)
};

}  // namespace lintel::groundtruth
