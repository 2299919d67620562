# Reusable nodes. PCL stays private: headers under nodes/ only forward-declare PCL types,
# so code that links lintel_nodes does not pay for PCL's compile time.

# The io family (dataset, PCD and image readers, the sources and sinks) and the port types are
# their own library, lintel_io: it is what reads untrusted input, so the sanitizer subset
# (scripts/ci_sanitize.sh) and the fuzz targets build it without the detection families.
add_library(lintel_io
  common/types.cpp
  common/image_types.cpp
  io/dataset.cpp
  io/pcd_load.cpp
  io/cloud_frames.cpp
  io/pcd_source.cpp
  io/dataset_source.cpp
  io/jsonl_writer.cpp
  io/jsonl_sink.cpp
  io/image_frames.cpp
  io/image_source.cpp
  io/stereo_source.cpp
  io/depth_to_color.cpp
  io/rgbd_source.cpp
  io/overlay_sink.cpp
  io/register.cpp)
target_include_directories(lintel_io PUBLIC ${PROJECT_SOURCE_DIR})
# PCL's include dirs are SYSTEM so its own warnings do not drown ours.
target_include_directories(lintel_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
# OpenCV is public: image port types (nodes/common/image_types.hpp) hold cv::Mat.
target_include_directories(lintel_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_io PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lintel_io
  PUBLIC lintel_graph Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE ${PCL_LIBRARIES} TBB::tbb nlohmann_json::nlohmann_json yaml-cpp lintel_warnings)

# The detection families. Each lists its sources in <family>/sources.cmake (appending to
# LINTEL_NODE_SOURCES).
set(LINTEL_NODE_SOURCES register_all.cpp)
include(cloud/sources.cmake)
include(laser/sources.cmake)
include(doorway/sources.cmake)
include(image/sources.cmake)
include(stereo/sources.cmake)
include(fusion/sources.cmake)
include(detect/sources.cmake)
add_library(lintel_nodes ${LINTEL_NODE_SOURCES})
target_include_directories(lintel_nodes PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_nodes SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_nodes PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lintel_nodes
  PUBLIC lintel_io lintel_graph Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE ${PCL_LIBRARIES} TBB::tbb nlohmann_json::nlohmann_json yaml-cpp lintel_warnings)
