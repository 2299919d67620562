list(APPEND LINTEL_NODE_SOURCES
  laser/scan.cpp
  laser/surface.cpp
  laser/plane_fit.cpp
  laser/door_candidates.cpp
  laser/handle_detection.cpp
  laser/doors_node.cpp
  laser/handles_node.cpp
  laser/merge_scans_node.cpp
  laser/register.cpp)
