// node_registry() of the node-family tests: every family (lintel::register_all).
#include "nodes/register_all.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {

const graph::Registry& node_registry() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    register_all(r);
    return r;
  }();
  return registry;
}

}  // namespace lintel::testing
