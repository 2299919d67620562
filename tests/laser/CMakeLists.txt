# Unit tests of the laser family (Rusu et al. 2009): step functions and nodes on small
# hand-made scans with known answers.
add_executable(lintel_laser_tests
  laser_scenes.cpp
  test_laser_steps.cpp
  test_laser_nodes.cpp
  test_laser_sim.cpp)
target_include_directories(lintel_laser_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_laser_tests PRIVATE ${PCL_DEFINITIONS}
                                                      LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_laser_tests PRIVATE lintel_node_test_utils lintel_node_registry_all lintel_nodes lintel_io lintel_sim lintel_test_support lintel_graph GTest::gtest_main
                                                 ${PCL_COMMON_LIBRARIES} nlohmann_json::nlohmann_json
                                                 lintel_warnings)
gtest_discover_tests(lintel_laser_tests DISCOVERY_TIMEOUT 60)
