# The ROS 1 adapter's outputs (docs/ros.md "Markers", "Results message", "Bag output"): no
# master is needed. Two programs because Debian's message headers are C++17-only
# (shared/ros1.md): the marker and message tests are C++17; the node tests, through
# graph::NodeHarness, are C++20 and read bags through a C++17 helper with a ROS-free header.

add_executable(lintel_ros_publish_tests17 test_markers.cpp test_results_msg.cpp)
set_target_properties(lintel_ros_publish_tests17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(lintel_ros_publish_tests17 SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS})
target_link_libraries(lintel_ros_publish_tests17 PRIVATE lintel_ros17 ${roscpp_LIBRARIES}
                                                         GTest::gtest_main lintel_warnings)
gtest_discover_tests(lintel_ros_publish_tests17 DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)

add_library(lintel_ros_bag_reader17 STATIC bag_reader17.cpp)
set_target_properties(lintel_ros_bag_reader17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(lintel_ros_bag_reader17 SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS}
                                                                  ${rosbag_INCLUDE_DIRS})
target_link_libraries(lintel_ros_bag_reader17 PUBLIC lintel_ros17
                                              PRIVATE ${rosbag_LIBRARIES} ${roscpp_LIBRARIES}
                                                      lintel_warnings)

add_executable(lintel_ros_publish_tests test_sinks.cpp)
target_link_libraries(lintel_ros_publish_tests PRIVATE lintel_ros lintel_ros_bag_reader17
                                                       lintel_test_support GTest::gtest_main
                                                       lintel_warnings)
gtest_discover_tests(lintel_ros_publish_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ros)

# ROS's own Python tools read what lintel writes: the generated lintel_msgs module imports, and
# `rostopic echo -b` decodes a results bag written by ResultsBagWriter.
add_executable(lintel_ros_write_results_bag write_results_bag.cpp)
target_link_libraries(lintel_ros_write_results_bag PRIVATE lintel_ros lintel_warnings)
get_target_property(LINTEL_MSG_PYTHONPATH lintel_msgs_generate LINTEL_PYTHONPATH)
add_test(NAME ros_publish.python_imports_lintel_msgs
         COMMAND /usr/bin/python3 -c
                 "import lintel_msgs.msg as m; r = m.Results(); r.doors.append(m.Door(state='ajar')); assert r._type == 'lintel_msgs/Results' and m.Door.UNKNOWN == -1, r._type")
set_tests_properties(ros_publish.python_imports_lintel_msgs PROPERTIES
                     ENVIRONMENT "PYTHONPATH=${LINTEL_MSG_PYTHONPATH}" LABELS ros)
add_test(NAME ros_publish.rostopic_echo_reads_a_results_bag
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/rostopic_echo_bag.sh
                 $<TARGET_FILE:lintel_ros_write_results_bag> ${LINTEL_MSG_PYTHONPATH})
set_tests_properties(ros_publish.rostopic_echo_reads_a_results_bag PROPERTIES LABELS ros
                     TIMEOUT 60)

# ros/lintel.rviz and ros/lintel_replay.launch parse, name the code's topics and marker
# namespaces, and roslaunch finds the lintel program through the build's package folder.
get_target_property(LINTEL_ROS_PACKAGE_PATH lintel_rospkg LINTEL_ROS_PACKAGE_PATH)
add_test(NAME ros_publish.rviz_and_launch_files
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_rviz_launch.py
                 ${PROJECT_SOURCE_DIR} ${LINTEL_ROS_PACKAGE_PATH} $<TARGET_FILE:lintel>)
set_tests_properties(ros_publish.rviz_and_launch_files PROPERTIES LABELS ros TIMEOUT 120)

# ros.publisher on a live master (roscore inside `unshare -n`, ~10 s).
add_library(lintel_ros_init17 STATIC ros_init17.cpp)
set_target_properties(lintel_ros_init17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(lintel_ros_init17 PUBLIC ${PROJECT_SOURCE_DIR}
                                             SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS})
target_link_libraries(lintel_ros_init17 PRIVATE ${roscpp_LIBRARIES} lintel_warnings)
add_executable(lintel_ros_live_publisher live_publisher.cpp)
target_link_libraries(lintel_ros_live_publisher PRIVATE lintel_ros lintel_ros_init17 lintel_graph
                                                        lintel_warnings)
add_test(NAME ros_publish.live_publisher
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_publisher.sh
                 $<TARGET_FILE:lintel_ros_live_publisher> ${LINTEL_MSG_PYTHONPATH})
set_tests_properties(ros_publish.live_publisher PROPERTIES LABELS ros TIMEOUT 120)
