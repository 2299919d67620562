// Registers the cloud family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace cloud {
graph::NodeSpec crop_box_spec();          // crop_box.cpp
graph::NodeSpec voxel_downsample_spec();  // voxel_downsample.cpp
graph::NodeSpec transform_spec();         // transform.cpp
}  // namespace cloud

void register_cloud(graph::Registry& registry) {
  registry.add(cloud::crop_box_spec());
  registry.add(cloud::voxel_downsample_spec());
  registry.add(cloud::transform_spec());
}

}  // namespace lintel
