// Registers the detect family (2D detections from box files and ONNX models through OpenCV
// DNN, handle heat-map decoding). Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace detect {
graph::NodeSpec box_file_spec();        // box_file_node.cpp
graph::NodeSpec onnx_spec();            // onnx_detector.cpp
graph::NodeSpec handle_heatmap_spec();  // handle_heatmap.cpp
}  // namespace detect

void register_detect(graph::Registry& registry) {
  registry.add(detect::box_file_spec());
  registry.add(detect::onnx_spec());
  registry.add(detect::handle_heatmap_spec());
}

}  // namespace lintel
