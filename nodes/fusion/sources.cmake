list(APPEND LINTEL_NODE_SOURCES
  fusion/door_edges.cpp
  fusion/door_measurement.cpp
  fusion/measure_door_node.cpp
  fusion/register.cpp)
