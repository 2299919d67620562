// Registers the laser family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {

void register_laser(graph::Registry& registry) { (void)registry; }

}  // namespace lintel
