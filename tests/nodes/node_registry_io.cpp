// node_registry() of the io tests (sanitizer subset): the probe nodes and the io family only,
// so the program links lintel_io without the detection families.
#include "graph/registry.hpp"
#include "nodes/register_all.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {

const graph::Registry& node_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    graph::register_probe(r);
    register_io(r);
    return r;
  }();
  return registry;
}

}  // namespace lintel::testing
