// Shared helpers for the node tests: a registry with every node, temporary folders, and
// small hand-made clouds and datasets with known contents.
#pragma once

#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "graph/registry.hpp"
#include "nodes/common/types.hpp"
#include "tests/helpers.hpp"

namespace lintel::testing {

inline const float kNaN = std::numeric_limits<float>::quiet_NaN();

// A cloud as the shared, const packet data nodes receive (include PCL where it is used).
template <class PointT>
std::shared_ptr<const pcl::PointCloud<PointT>> share(pcl::PointCloud<PointT> cloud) {
  return std::make_shared<const pcl::PointCloud<PointT>>(std::move(cloud));
}

// The nodes the test program links, built once: every family (node_registry_all.cpp) or the
// probe and io nodes (node_registry_io.cpp, the io tests of the sanitizer subset).
const graph::Registry& node_registry();

// The probe nodes and the io family only (what the sanitizer subset's programs link), built once.
const graph::Registry& io_registry();

// A sensor.yaml with a `cloud` sensor at `xyz_rpy_deg` ("[0, 0, 1.2], rpy_deg: [0, 0, 90]").
std::string cloud_sensor_yaml(const std::string& xyz = "[0, 0, 0]",
                              const std::string& rpy_deg = "[0, 0, 0]");

// YAML flow-sequence text for a path, quoted so any temp path parses.
std::string quoted(const std::filesystem::path& path);

}  // namespace lintel::testing
