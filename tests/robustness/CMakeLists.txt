# Robustness suite (docs/robustness.md): framework faults in process, bad inputs through the
# lintel program, and regression tests for what the fuzzers found (fuzz/).
add_executable(test_robustness_graph test_robustness_graph.cpp)
target_link_libraries(test_robustness_graph PRIVATE lintel_test_support lintel_graph lintel_warnings
                                                    GTest::gtest_main)
gtest_discover_tests(test_robustness_graph DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS sanitize)
lintel_sanitize_subset(test_robustness_graph)

add_executable(test_robustness_cli test_robustness_cli.cpp)
target_link_libraries(test_robustness_cli PRIVATE lintel_test_support lintel_warnings ${OpenCV_LIBS}
                                                  nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_robustness_cli SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(test_robustness_cli PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(test_robustness_cli lintel)
gtest_discover_tests(test_robustness_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The readers on bad input and the fuzz-finding regressions (sanitizer subset: lintel_io only).
add_executable(test_robustness_readers test_robustness_readers.cpp)
target_link_libraries(test_robustness_readers PRIVATE lintel_node_test_utils lintel_test_support lintel_io lintel_warnings
                                                      GTest::gtest_main ${PCL_COMMON_LIBRARIES})
target_compile_definitions(test_robustness_readers PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                           ${PCL_DEFINITIONS})
target_include_directories(test_robustness_readers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
gtest_discover_tests(test_robustness_readers DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS sanitize)
lintel_sanitize_subset(test_robustness_readers)
