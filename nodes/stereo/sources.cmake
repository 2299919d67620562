list(APPEND LINTEL_NODE_SOURCES
  stereo/register.cpp)
