# ROS 1 adapter tests (docs/ros.md), built when the adapter is (LINTEL_HAVE_ROS). Every file here
# includes ROS headers, so the fixtures library and the test program are C++17 like lintel_ros17
# (shared/ros1.md).
#   lintel_ros_test_fixtures  the tiny dataset, its bag and the broken bags (bag_fixtures.hpp)
#   lintel_ros_tests          write_dataset_bag read back with rosbag::View, lintel sim --bag;
#                             the bag reader (BagFrames) on those bags and on the broken ones
set(LINTEL_ROS_TEST_INCLUDES ${roscpp_INCLUDE_DIRS} ${rosbag_INCLUDE_DIRS} ${cv_bridge_INCLUDE_DIRS}
                             ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
set(LINTEL_ROS_TEST_LIBRARIES ${rosbag_LIBRARIES} ${roscpp_LIBRARIES} ${LINTEL_CV_BRIDGE_LIBRARY}
                              ${PCL_LIBRARIES} ${OpenCV_LIBS})

add_library(lintel_ros_test_fixtures STATIC bag_fixtures.cpp)
set_target_properties(lintel_ros_test_fixtures PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(lintel_ros_test_fixtures PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_ros_test_fixtures SYSTEM PRIVATE ${LINTEL_ROS_TEST_INCLUDES})
target_compile_definitions(lintel_ros_test_fixtures PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lintel_ros_test_fixtures PUBLIC lintel_ros17
                                               PRIVATE ${LINTEL_ROS_TEST_LIBRARIES} lintel_warnings)

add_executable(lintel_ros_tests test_bag_writer.cpp test_bag_frames.cpp)
set_target_properties(lintel_ros_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(lintel_ros_tests SYSTEM PRIVATE ${LINTEL_ROS_TEST_INCLUDES})
target_compile_definitions(lintel_ros_tests PRIVATE ${PCL_DEFINITIONS}
                                                    LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    LINTEL_BINARY="$<TARGET_FILE:lintel>")
target_link_libraries(lintel_ros_tests PRIVATE lintel_ros_test_fixtures lintel_ros17 lintel_io
                                               ${LINTEL_ROS_TEST_LIBRARIES} GTest::gtest_main
                                               lintel_warnings)
add_dependencies(lintel_ros_tests lintel)
gtest_discover_tests(lintel_ros_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
