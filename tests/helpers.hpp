// Shared test helpers (library lintel_test_support): temporary folders and pipelines of
// probe nodes. Used by the framework tests and the node tests.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graph/executor.hpp"
#include "graph/registry.hpp"

namespace lintel::testing {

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

// A registry holding only the probe nodes.
const graph::Registry& probe_registry();

// Loads and validates pipeline text; `plan` is set only when there were no errors.
struct Loaded {
  graph::Diagnostics diagnostics;
  std::optional<graph::Plan> plan;
};
Loaded load_text(const TempDir& dir, const std::string& yaml,
                 const graph::LoadOptions& options = {},
                 const graph::Registry& registry = probe_registry());

// Runs a valid plan.
graph::RunReport run_plan(const graph::Plan& plan, graph::RunOptions options = {});

}  // namespace lintel::testing
