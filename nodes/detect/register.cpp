// Registers the detect family (2D detections from box files and ONNX models through OpenCV
// DNN, handle heat-map decoding). Each spec function lives beside its node.
#include "nodes/register_all.hpp"

namespace lintel {
namespace detect {}  // namespace detect

void register_detect(graph::Registry& registry) { (void)registry; }

}  // namespace lintel
