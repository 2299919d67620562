#include <unistd.h>
#include <atomic>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tests/helpers.hpp"

namespace lintel::testing {

namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = fs::temp_directory_path() /
          ("lintel-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

fs::path TempDir::write(const std::string& name, const std::string& text) const {
  const fs::path file = path_ / name;
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> read_lines(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

const graph::Registry& probe_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    graph::register_probe(r);
    return r;
  }();
  return registry;
}

Loaded load_text(const TempDir& dir, const std::string& yaml, const graph::LoadOptions& options,
                 const graph::Registry& registry) {
  Loaded loaded;
  const std::string file = dir.write("pipeline.yaml", yaml);
  const graph::PipelineDoc doc = graph::load_pipeline(file, options, loaded.diagnostics);
  // Validate even after load errors, so every problem is reported at once.
  loaded.plan = graph::validate(doc, registry, loaded.diagnostics);
  return loaded;
}

graph::RunReport run_plan(const graph::Plan& plan, graph::RunOptions options) {
  graph::Executor executor(plan, std::move(options));
  return executor.run();
}

}  // namespace lintel::testing
