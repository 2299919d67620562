# node_test_utils.hpp's helpers, and its node_registry() with every family; the io tests below
# have their own registry of the io family only.
add_library(lintel_node_test_utils STATIC node_test_utils.cpp)
target_link_libraries(lintel_node_test_utils PUBLIC lintel_io lintel_test_support PRIVATE lintel_warnings)
add_library(lintel_node_registry_all STATIC node_registry_all.cpp)
target_link_libraries(lintel_node_registry_all PUBLIC lintel_nodes PRIVATE lintel_warnings)

# Unit tests of the cloud nodes and handle growing, run through graph::NodeHarness.
add_executable(lintel_node_tests
  test_handle_grow.cpp
  test_cloud_nodes.cpp
  test_cloud_sac.cpp
  test_cloud_normals.cpp
  test_cloud_geometry.cpp
  test_cloud_pipeline.cpp)
target_include_directories(lintel_node_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_node_tests PRIVATE ${PCL_DEFINITIONS}
                                                     LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_node_tests PRIVATE lintel_node_test_utils lintel_node_registry_all lintel_nodes lintel_test_support lintel_graph GTest::gtest_main
                                                ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json
                                                lintel_warnings)
gtest_discover_tests(lintel_node_tests DISCOVERY_TIMEOUT 60)

# The io family: dataset reader, PCD and image sources, JSON Lines and overlay sinks
# (sanitizer subset: links lintel_io, not the detection families).
add_executable(lintel_io_tests
  node_registry_io.cpp
  test_dataset.cpp
  test_pcd_source.cpp
  test_jsonl_sink.cpp
  test_image_sources.cpp
  test_overlay_sink.cpp)
target_include_directories(lintel_io_tests SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(lintel_io_tests PRIVATE ${PCL_DEFINITIONS}
                                                   LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_io_tests PRIVATE lintel_node_test_utils lintel_io lintel_test_support lintel_graph GTest::gtest_main
                                              ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} nlohmann_json::nlohmann_json
                                              lintel_warnings)
gtest_discover_tests(lintel_io_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS sanitize)
lintel_sanitize_subset(lintel_io_tests)
