# Unit tests of the image family (nodes/image/, DRC poster section A): every node through
# graph::NodeHarness on synthetic images with known answers, the 2D chain on drawn doors at
# several sizes, bad input, and pipelines/image_doors.yaml through the lintel program.
add_executable(lintel_image_tests
  synthetic_images.cpp
  test_filters.cpp
  test_lines.cpp
  test_door_pairs.cpp
  test_image_pipeline.cpp
  test_working_size.cpp
  test_scale_agreement.cpp)
target_compile_definitions(lintel_image_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                      LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_image_tests lintel)
target_link_libraries(lintel_image_tests PRIVATE lintel_node_test_utils lintel_node_registry_all lintel_nodes lintel_test_support lintel_graph
                                                 GTest::gtest_main nlohmann_json::nlohmann_json
                                                 lintel_warnings)
gtest_discover_tests(lintel_image_tests DISCOVERY_TIMEOUT 60)
