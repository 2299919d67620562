# Reusable nodes. PCL stays private: headers under nodes/ only forward-declare PCL types,
# so code that links lintel_nodes does not pay for PCL's compile time.

add_library(lintel_nodes
  common/types.cpp
  register_all.cpp
  io/dataset.cpp
  io/pcd_load.cpp
  io/cloud_frames.cpp
  io/pcd_source.cpp
  io/dataset_source.cpp
  io/jsonl_writer.cpp
  io/jsonl_sink.cpp
  io/register.cpp
  cloud/crop_box.cpp
  cloud/voxel_downsample.cpp
  cloud/transform.cpp
  cloud/register.cpp)
target_include_directories(lintel_nodes PUBLIC ${PROJECT_SOURCE_DIR})
# PCL's include dirs are SYSTEM so its own warnings do not drown ours.
target_include_directories(lintel_nodes SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_nodes PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lintel_nodes
  PUBLIC lintel_graph Eigen3::Eigen
  PRIVATE ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} ${PCL_FILTERS_LIBRARIES} nlohmann_json::nlohmann_json yaml-cpp lintel_warnings)
