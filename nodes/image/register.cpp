// Registers the image family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {

void register_image(graph::Registry& registry) {
  (void)registry;
}

}  // namespace lintel
