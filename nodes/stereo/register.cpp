// Registers the stereo family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {

void register_stereo(graph::Registry& registry) {
  (void)registry;
}

}  // namespace lintel
