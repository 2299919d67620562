#include "node_test_utils.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "nodes/register_all.hpp"

namespace lintel::testing {
namespace fs = std::filesystem;

const graph::Registry& io_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    graph::register_probe(r);
    register_io(r);
    return r;
  }();
  return registry;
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
