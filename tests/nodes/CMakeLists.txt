# Unit tests of the node families (io, cloud), run through graph::NodeHarness/SourceHarness.
add_executable(lintel_node_tests
  node_test_utils.cpp
  test_dataset.cpp
  test_pcd_source.cpp
  test_jsonl_sink.cpp
  test_image_sources.cpp
  test_overlay_sink.cpp
  test_handle_grow.cpp
  test_cloud_nodes.cpp
  test_cloud_sac.cpp
  test_cloud_normals.cpp
  test_cloud_geometry.cpp
  test_cloud_pipeline.cpp)
target_include_directories(lintel_node_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_node_tests PRIVATE ${PCL_DEFINITIONS}
                                                     LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_node_tests PRIVATE lintel_nodes lintel_test_support lintel_graph GTest::gtest_main
                                                ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json
                                                lintel_warnings)
gtest_discover_tests(lintel_node_tests DISCOVERY_TIMEOUT 60)
