include(GoogleTest)

# Temporary folders, probe pipelines and file helpers shared by every test program.
add_library(lintel_test_support STATIC helpers.cpp)
target_link_libraries(lintel_test_support PUBLIC lintel_graph PRIVATE lintel_warnings)

add_executable(lintel_tests
  test_loader.cpp
  test_validator.cpp
  test_executor.cpp
  test_cli.cpp)
target_link_libraries(lintel_tests PRIVATE lintel_test_support lintel_graph lintel_warnings
                                           nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(lintel_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_tests lintel)
gtest_discover_tests(lintel_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

add_subdirectory(nodes)
# Families whose folders hold their own test programs.
foreach(family laser doorway image stereo fusion detect)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
add_subdirectory(sim)
add_subdirectory(batch)
add_subdirectory(groundtruth)
# Bad input, faults and fuzz-finding regressions (docs/robustness.md).
add_subdirectory(robustness)
# Hand-eye calibration tests (tests/calibration/), when the calibration library is present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration/CMakeLists.txt AND TARGET lintel_calibration)
  add_subdirectory(calibration)
endif()
