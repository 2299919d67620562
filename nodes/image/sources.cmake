list(APPEND LINTEL_NODE_SOURCES
  image/register.cpp)
