#include "nodes/register_all.hpp"

namespace lintel {

void register_all(graph::Registry& registry) {
  graph::register_probe(registry);
  register_io(registry);
  register_cloud(registry);
  register_laser(registry);
  register_doorway(registry);
  register_image(registry);
  register_stereo(registry);
  register_fusion(registry);
  register_detect(registry);
}

const graph::Registry& all_nodes() {
  static const graph::Registry registry = [] {
    graph::Registry r;
    register_all(r);
    return r;
  }();
  return registry;
}

}  // namespace lintel
