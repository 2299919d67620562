list(APPEND LINTEL_NODE_SOURCES
  fusion/door_edges.cpp
  fusion/door_measurement.cpp
  fusion/measure_door_node.cpp
  fusion/measurement_params.cpp
  fusion/kalman.cpp
  fusion/reprojection.cpp
  fusion/box_selector.cpp
  fusion/door_tracker_core.cpp
  fusion/door_tracker.cpp
  fusion/register.cpp)
