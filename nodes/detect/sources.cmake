list(APPEND LINTEL_NODE_SOURCES
  detect/class_names.cpp
  detect/onnx_model.cpp
  detect/yolo_decode.cpp
  detect/onnx_detector.cpp
  detect/box_file.cpp
  detect/box_file_node.cpp
  detect/heatmap_decode.cpp
  detect/handle_heatmap.cpp
  detect/register.cpp)
