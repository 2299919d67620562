list(APPEND LINTEL_NODE_SOURCES
  doorway/wall_fit.cpp
  doorway/stripe_gaps.cpp
  doorway/opening.cpp
  doorway/cloud_points.cpp
  doorway/detect.cpp
  doorway/pcl_baseline.cpp
  doorway/register.cpp)
