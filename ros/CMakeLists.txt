# The optional ROS 1 adapter (docs/ros.md), built when the top-level CMakeLists finds Debian's
# ROS 1 packages (LINTEL_HAVE_ROS).
#
# Two libraries, because Debian's message headers do not compile as C++20 (shared/ros1.md):
#   lintel_ros17  every file that includes a ROS header, compiled as C++17; it talks to the rest
#                 of lintel only through headers without ROS types (ros/frames.hpp, ...);
#   lintel_ros    the graph nodes (sources, sinks) and the CLI's glue, C++20 like the core.

# lintel_msgs (msg/, docs/ros.md "Results message"): our own message type, generated without
# catkin by Debian's gencpp and genpy. The C++ headers go to gen/cpp/lintel_msgs/ (included by
# lintel_ros17 only), the Python module to gen/py/lintel_msgs/ (put on PYTHONPATH so that
# `rostopic echo` and `rosbag` can decode it).
set(LINTEL_MSG_NAMES Handle Door Doorway Box Results)
set(LINTEL_MSG_DIR ${PROJECT_SOURCE_DIR}/msg)
set(LINTEL_MSG_GEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(LINTEL_MSG_SEARCH -Ilintel_msgs:${LINTEL_MSG_DIR} -Istd_msgs:/usr/share/std_msgs/msg
                      -Igeometry_msgs:/usr/share/geometry_msgs/msg)
set(LINTEL_MSG_FILES "")
foreach(name ${LINTEL_MSG_NAMES})
  list(APPEND LINTEL_MSG_FILES ${LINTEL_MSG_DIR}/${name}.msg)
endforeach()
set(LINTEL_MSG_OUTPUTS "")
foreach(name ${LINTEL_MSG_NAMES})
  set(header ${LINTEL_MSG_GEN_DIR}/cpp/lintel_msgs/${name}.h)
  set(module ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/msg/_${name}.py)
  # A message's header embeds the definitions of the messages it uses, so every output
  # depends on every .msg file.
  add_custom_command(
    OUTPUT ${header} ${module}
    COMMAND ${Python3_EXECUTABLE} /usr/lib/gencpp/gen_cpp.py ${LINTEL_MSG_DIR}/${name}.msg
            -p lintel_msgs -o ${LINTEL_MSG_GEN_DIR}/cpp/lintel_msgs -e /usr/share/gencpp
            ${LINTEL_MSG_SEARCH}
    COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/genmsg_py.py ${LINTEL_MSG_DIR}/${name}.msg
            -p lintel_msgs -o ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/msg ${LINTEL_MSG_SEARCH}
    DEPENDS ${LINTEL_MSG_FILES}
    COMMENT "lintel_msgs: generating ${name}.h and _${name}.py"
    VERBATIM)
  list(APPEND LINTEL_MSG_OUTPUTS ${header} ${module})
endforeach()
add_custom_command(
  OUTPUT ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/msg/__init__.py ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/__init__.py
  COMMAND ${Python3_EXECUTABLE} /usr/lib/genpy/genmsg_py.py --initpy -p lintel_msgs
          -o ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/msg
  COMMAND ${CMAKE_COMMAND} -E touch ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/__init__.py
  DEPENDS ${LINTEL_MSG_OUTPUTS}
  COMMENT "lintel_msgs: generating the Python package's __init__.py"
  VERBATIM)
add_custom_target(lintel_msgs_generate
  DEPENDS ${LINTEL_MSG_OUTPUTS} ${LINTEL_MSG_GEN_DIR}/py/lintel_msgs/msg/__init__.py)
# Where the Python module is, for tests and docs/ros.md's `rostopic echo` line.
set_target_properties(lintel_msgs_generate PROPERTIES LINTEL_PYTHONPATH ${LINTEL_MSG_GEN_DIR}/py)

add_library(lintel_ros17 STATIC
  bag_frames.cpp
  bag_writer.cpp
  convert17.cpp
  live_frames.cpp
  markers.cpp
  results_msg.cpp
  publisher17.cpp
  results_bag17.cpp)
add_dependencies(lintel_ros17 lintel_msgs_generate)
set_target_properties(lintel_ros17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                                              POSITION_INDEPENDENT_CODE ON)
target_include_directories(lintel_ros17 PUBLIC ${PROJECT_SOURCE_DIR})
# PUBLIC: ros/markers.hpp and ros/results_msg.hpp (C++17-internal) name the generated types.
target_include_directories(lintel_ros17 SYSTEM PUBLIC ${LINTEL_MSG_GEN_DIR}/cpp)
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
  sources.cpp
  publish_sink.cpp
  bag_sink.cpp)
target_include_directories(lintel_ros PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_ros SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_ros PUBLIC LINTEL_WITH_ROS=1)
target_link_libraries(lintel_ros
  PUBLIC lintel_ros17 lintel_io lintel_graph
  PRIVATE lintel_groundtruth ${PCL_LIBRARIES} lintel_warnings)

# roslaunch starts programs by package and lintel is not a catkin package: rospkg/lintel holds
# a package.xml and a link to the lintel program, so that ros/lintel_replay.launch can start it
# once rospkg/ is on ROS_PACKAGE_PATH (docs/ros.md "RViz").
set(LINTEL_ROSPKG_DIR ${CMAKE_CURRENT_BINARY_DIR}/rospkg/lintel)
file(WRITE ${LINTEL_ROSPKG_DIR}/package.xml [=[<?xml version="1.0"?>
<package format="2">
  <name>lintel</name>
  <version>0.0.0</version>
  <description>Not a catkin package: this folder lets roslaunch find the lintel program.</description>
  <maintainer email="maintainers@example.invalid">lintel</maintainer>
  <license>BSD</license>
</package>
]=])
add_custom_target(lintel_rospkg ALL
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:lintel> ${LINTEL_ROSPKG_DIR}/lintel
  COMMENT "ros/rospkg/lintel: linking the lintel program for roslaunch"
  VERBATIM)
set_target_properties(lintel_rospkg PROPERTIES LINTEL_ROS_PACKAGE_PATH ${CMAKE_CURRENT_BINARY_DIR}/rospkg)
