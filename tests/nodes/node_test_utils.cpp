#include "node_test_utils.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "nodes/register_all.hpp"

namespace lintel::testing {
namespace fs = std::filesystem;

const graph::Registry& node_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    register_all(r);
    return r;
  }();
  return registry;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
  path_ = fs::temp_directory_path() /
          ("lintel_node_test_" + std::to_string(stamp) + "_" + std::to_string(counter++));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

fs::path TempDir::write(const std::string& name, const std::string& text) const {
  const fs::path file = path_ / name;
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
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

std::string cloud_sensor_yaml(const std::string& xyz, const std::string& rpy_deg) {
  return "format: lintel-dataset\n"
         "version: 1\n"
         "sensors:\n"
         "  cloud:\n"
         "    frame: laser\n"
         "    T_base_sensor: {xyz: " +
         xyz + ", rpy_deg: " + rpy_deg + "}\n";
}

std::string quoted(const fs::path& path) {
  // Built with append: GCC 12 warns falsely (-Wrestrict) on "literal" + string + "literal".
  std::string out(1, '"');
  out.append(path.string());
  out.push_back('"');
  return out;
}

}  // namespace lintel::testing
