list(APPEND LINTEL_NODE_SOURCES
  detect/register.cpp)
