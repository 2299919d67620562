// Registers the io family. Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace io {
graph::NodeSpec pcd_source_spec();      // pcd_source.cpp
graph::NodeSpec dataset_source_spec();  // dataset_source.cpp
graph::NodeSpec jsonl_sink_spec();      // jsonl_sink.cpp
graph::NodeSpec image_source_spec();    // image_source.cpp
graph::NodeSpec stereo_source_spec();   // stereo_source.cpp
graph::NodeSpec overlay_sink_spec();    // overlay_sink.cpp
graph::NodeSpec rgbd_source_spec();     // rgbd_source.cpp
}  // namespace io

void register_io(graph::Registry& registry) {
  registry.add(io::pcd_source_spec());
  registry.add(io::dataset_source_spec());
  registry.add(io::jsonl_sink_spec());
  registry.add(io::image_source_spec());
  registry.add(io::stereo_source_spec());
  registry.add(io::overlay_sink_spec());
  registry.add(io::rgbd_source_spec());
}

}  // namespace lintel
