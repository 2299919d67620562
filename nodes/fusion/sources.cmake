list(APPEND LINTEL_NODE_SOURCES
  fusion/register.cpp)
