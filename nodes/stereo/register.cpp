// Registers the stereo family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace stereo {
graph::NodeSpec disparity_spec();   // disparity.cpp
graph::NodeSpec door_lines_spec();  // door_lines.cpp
graph::NodeSpec vote_spec();        // vote.cpp
}  // namespace stereo

void register_stereo(graph::Registry& registry) {
  registry.add(stereo::disparity_spec());
  registry.add(stereo::door_lines_spec());
  registry.add(stereo::vote_spec());
}

}  // namespace lintel
