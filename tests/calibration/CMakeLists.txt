# Hand-eye calibration tests (lintel_calibration): synthetic exact and noisy data, degenerate
# inputs, eye to hand, covariance, file formats, and end to end on rendered simulator images.
add_executable(lintel_calibration_tests
  test_solver.cpp
  test_degenerate.cpp
  test_files.cpp
  test_rendered.cpp)
target_include_directories(lintel_calibration_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_calibration_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lintel_calibration_tests PRIVATE lintel_calibration lintel_sim lintel_test_support
                      nlohmann_json::nlohmann_json ${OpenCV_LIBS} GTest::gtest_main lintel_warnings)
gtest_discover_tests(lintel_calibration_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
