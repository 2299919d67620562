#include "sim_test_utils.hpp"

#include <cmath>
#include <sstream>

namespace lintel::sim::testing {

Built build(const std::string& yaml) {
  Built built;
  built.scenario = parse_scenario(yaml, "test.yaml");
  build_scene(built.scenario.scene, *built.scene);
  return built;
}

std::string frontal_wall_yaml(double distance, const std::string& sensors,
                              const std::string& extra_walls) {
  // Wall centre line at distance + thickness / 2, so the front face is exactly at `distance`.
  std::ostringstream text;
  text.precision(12);
  text << "name: test\n"
       << "scene:\n"
       << "  floor: false\n"
       << "  walls:\n"
       << "    - id: target\n"
       << "      start: [" << distance + 0.05 << ", -30]\n"
       << "      end: [" << distance + 0.05 << ", 30]\n"
       << "      height: 20\n"
       << "      thickness: 0.1\n"
       << extra_walls << "sensors:\n"
       << sensors;
  return text.str();
}

std::vector<double> centre_patch(const DepthImage& depth, int half_size) {
  std::vector<double> values;
  for (int v = depth.height / 2 - half_size; v < depth.height / 2 + half_size; ++v)
    for (int u = depth.width / 2 - half_size; u < depth.width / 2 + half_size; ++u) {
      const float z = depth.z[static_cast<std::size_t>(v * depth.width + u)];
      if (z > 0) values.push_back(z);
    }
  return values;
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (const double v : values) sum += v;
  return values.empty() ? 0 : sum / static_cast<double>(values.size());
}

double stddev(const std::vector<double>& values) {
  const double m = mean(values);
  double sum = 0;
  for (const double v : values) sum += (v - m) * (v - m);
  return values.size() < 2 ? 0 : std::sqrt(sum / static_cast<double>(values.size() - 1));
}

}  // namespace lintel::sim::testing
