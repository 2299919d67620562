// node_registry() of the io tests (sanitizer subset): the probe nodes and the io family only,
// so the program links lintel_io without the detection families.
#include "tests/nodes/node_test_utils.hpp"

namespace lintel::testing {

const graph::Registry& node_registry() {
  return io_registry();
}

}  // namespace lintel::testing
