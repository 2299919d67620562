// Shared helpers for the node tests: a registry with every node, temporary folders, and
// small hand-made clouds and datasets with known contents.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graph/registry.hpp"
#include "nodes/common/types.hpp"

namespace lintel::testing {

// Every node family (lintel::register_all), built once.
const graph::Registry& node_registry();

// A fresh, empty folder under the system temp dir, removed when the object goes.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to path()/name (creating folders) and returns the full path.
  std::filesystem::path write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path path_;
};

std::string read_text(const std::filesystem::path& file);
std::vector<std::string> read_lines(const std::filesystem::path& file);

// A sensor.yaml with a `cloud` sensor at `xyz_rpy_deg` ("[0, 0, 1.2], rpy_deg: [0, 0, 90]").
std::string cloud_sensor_yaml(const std::string& xyz = "[0, 0, 0]",
                              const std::string& rpy_deg = "[0, 0, 0]");

// YAML flow-sequence text for a path, quoted so any temp path parses.
std::string quoted(const std::filesystem::path& path);

}  // namespace lintel::testing
