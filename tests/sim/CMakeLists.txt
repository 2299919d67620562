# Simulator tests: sensor models against their specifications, scene geometry, ground truth,
# dataset output (read back with the strict nodes/io/dataset.hpp reader) and scenario errors.
add_executable(lintel_sim_tests
  sim_test_utils.cpp
  test_geometry.cpp
  test_depth_model.cpp
  test_laser_model.cpp
  test_simulate.cpp
  test_tags.cpp)
target_include_directories(lintel_sim_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_sim_tests PRIVATE ${PCL_DEFINITIONS}
                                                    LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_sim_tests PRIVATE lintel_sim lintel_nodes lintel_test_support
                                               GTest::gtest_main nlohmann_json::nlohmann_json
                                               apriltag::apriltag
                                               ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES}
                                               ${OpenCV_LIBS} lintel_warnings)
gtest_discover_tests(lintel_sim_tests DISCOVERY_TIMEOUT 60)
