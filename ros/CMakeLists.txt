# The optional ROS 1 adapter (docs/ros.md), built when the top-level CMakeLists finds Debian's
# ROS 1 packages (LINTEL_HAVE_ROS).
#
# Two libraries, because Debian's message headers do not compile as C++20 (shared/ros1.md):
#   lintel_ros17  every file that includes a ROS header, compiled as C++17; it talks to the rest
#                 of lintel only through headers without ROS types (ros/frames.hpp, ...);
#   lintel_ros    the graph nodes (sources, sinks) and the CLI's glue, C++20 like the core.

add_library(lintel_ros17 STATIC
  bag_frames.cpp
  bag_writer.cpp
  convert17.cpp
  live_frames.cpp)
set_target_properties(lintel_ros17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                              POSITION_INDEPENDENT_CODE ON)
target_include_directories(lintel_ros17 PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_ros17 SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS}
                                                      ${cv_bridge_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_include_directories(lintel_ros17 SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_ros17 PRIVATE ${PCL_DEFINITIONS})
# cv_bridge and pcl_conversions are linked by hand: their CMake variables drag in VTK, OpenNI
# and the OpenCV contrib libraries (shared/ros1.md).
target_link_libraries(lintel_ros17
  PUBLIC lintel_io Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE ${rosbag_LIBRARIES} ${roscpp_LIBRARIES} ${LINTEL_TF2_LIBRARY} ${LINTEL_CV_BRIDGE_LIBRARY}
          ${PCL_LIBRARIES} lintel_warnings)

add_library(lintel_ros STATIC
  bag_to_dataset.cpp
  register.cpp
  sources.cpp)
target_include_directories(lintel_ros PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_ros SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_ros PUBLIC LINTEL_WITH_ROS=1)
target_link_libraries(lintel_ros
  PUBLIC lintel_ros17 lintel_io lintel_graph
  PRIVATE lintel_groundtruth ${PCL_LIBRARIES} lintel_warnings)
