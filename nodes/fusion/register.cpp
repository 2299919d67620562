// Registers the fusion family (RGB-D door measurement, box selection, Kalman door tracking;
// Kalman thesis chapter 2). Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace fusion {
graph::NodeSpec measure_door_spec();  // measure_door_node.cpp
graph::NodeSpec door_tracker_spec();  // door_tracker.cpp
}  // namespace fusion

void register_fusion(graph::Registry& registry) {
  registry.add(fusion::measure_door_spec());
  registry.add(fusion::door_tracker_spec());
}

}  // namespace lintel
