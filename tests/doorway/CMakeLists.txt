# Unit tests of the doorway family (nodes/doorway/): the Algorithm 1 steps on hand-made
# points, the node through graph::NodeHarness on ray-cast scenes, the PCL baseline, and
# pipelines/wheelchair_kinect.yaml through the lintel program.
add_executable(lintel_doorway_tests
  scene_cloud.cpp
  test_stripe_gaps.cpp
  test_detector.cpp
  test_detect_node.cpp
  test_pipeline.cpp)
target_include_directories(lintel_doorway_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_doorway_tests PRIVATE ${PCL_DEFINITIONS}
                                                        LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_doorway_tests lintel)
target_link_libraries(lintel_doorway_tests PRIVATE lintel_nodes lintel_test_support lintel_graph
                                                   GTest::gtest_main ${PCL_COMMON_LIBRARIES}
                                                   ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json
                                                   lintel_warnings)
gtest_discover_tests(lintel_doorway_tests DISCOVERY_TIMEOUT 60)
