// Registers the doorway family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace doorway {
graph::NodeSpec detect_spec();  // detect.cpp
}  // namespace doorway

void register_doorway(graph::Registry& registry) {
  registry.add(doorway::detect_spec());
}

}  // namespace lintel
