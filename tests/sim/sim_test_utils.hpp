// Helpers for the simulator tests: scenes from YAML text, statistics over image patches.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace lintel::sim::testing {

// A scenario parsed from text (named "test.yaml" in messages) with its scene built.
struct Built {
  Scenario scenario;
  std::unique_ptr<Scene> scene = std::make_unique<Scene>();
};
Built build(const std::string& yaml);

// A scenario of one frontal wall whose front face is at x = distance (the camera at x = 0 looks
// along +x from 1 m height), plus extra scene/sensor YAML.
std::string frontal_wall_yaml(double distance, const std::string& sensors,
                              const std::string& extra_walls = "");

// Values of depth pixels (metres, 0 dropped) in a square patch around the image centre.
std::vector<double> centre_patch(const DepthImage& depth, int half_size);

double mean(const std::vector<double>& values);
double stddev(const std::vector<double>& values);

}  // namespace lintel::sim::testing
