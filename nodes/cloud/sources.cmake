list(APPEND LINTEL_NODE_SOURCES
  cloud/crop_box.cpp
  cloud/voxel_downsample.cpp
  cloud/transform.cpp
  cloud/register.cpp)
