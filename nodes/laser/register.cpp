// Registers the laser family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace laser {
graph::NodeSpec doors_spec();        // doors_node.cpp
graph::NodeSpec handles_spec();      // handles_node.cpp
graph::NodeSpec merge_scans_spec();  // merge_scans_node.cpp
}  // namespace laser

void register_laser(graph::Registry& registry) {
  registry.add(laser::doors_spec());
  registry.add(laser::handles_spec());
  registry.add(laser::merge_scans_spec());
}

}  // namespace lintel
