list(APPEND LINTEL_NODE_SOURCES
  laser/register.cpp)
