# lintel batch / batch-merge through the lintel program (docs/batch.md). The simulated
# datasets are made once into the build folder (under a lock) and shared by the test cases.
add_executable(lintel_batch_tests batch_test_support.cpp test_batch.cpp)
target_compile_definitions(lintel_batch_tests PRIVATE
  LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LINTEL_BINARY="$<TARGET_FILE:lintel>"
  LINTEL_BATCH_TEST_DATA="${CMAKE_CURRENT_BINARY_DIR}/batch_data")
add_dependencies(lintel_batch_tests lintel)
target_link_libraries(lintel_batch_tests PRIVATE lintel_test_support GTest::gtest_main
                                                 nlohmann_json::nlohmann_json lintel_warnings)
gtest_discover_tests(lintel_batch_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# lintel_batch in process over a reader-only pipeline (sanitizer subset).
add_executable(lintel_batch_inprocess_tests test_batch_inprocess.cpp)
target_link_libraries(lintel_batch_inprocess_tests PRIVATE lintel_batch lintel_node_test_utils lintel_io lintel_test_support
                                                           GTest::gtest_main lintel_warnings)
gtest_discover_tests(lintel_batch_inprocess_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS sanitize)
lintel_sanitize_subset(lintel_batch_inprocess_tests)
