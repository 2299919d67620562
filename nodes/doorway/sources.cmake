list(APPEND LINTEL_NODE_SOURCES
  doorway/register.cpp)
