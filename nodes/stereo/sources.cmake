list(APPEND LINTEL_NODE_SOURCES
  stereo/stereo_geometry.cpp
  stereo/edge_sampling.cpp
  stereo/disparity.cpp
  stereo/door_lines.cpp
  stereo/vote.cpp
  stereo/register.cpp)
