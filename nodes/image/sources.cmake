list(APPEND LINTEL_NODE_SOURCES
  image/resize.cpp
  image/equalize.cpp
  image/bilateral.cpp
  image/canny.cpp
  image/hough_lines.cpp
  image/door_pairs.cpp
  image/handle_region.cpp
  image/handle_grow.cpp
  image/merge_boxes.cpp
  image/map_to_input.cpp
  image/register.cpp)
