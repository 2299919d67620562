// node_registry() of the node-family tests: every family (lintel::register_all).
#include "nodes/register_all.hpp"
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {

const graph::Registry& node_registry() {
  return all_nodes();
}

}  // namespace lintel::testing
