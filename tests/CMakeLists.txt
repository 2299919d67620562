include(GoogleTest)

# The sanitizer subset (scripts/ci_sanitize.sh): the test programs that run in-process over the
# code that reads untrusted input (lintel_io, the dataset and PCD readers) and the code that
# runs everything else (lintel_graph, lintel_batch). `lintel_sanitize_subset(target)` puts a
# program in it: its tests get the ctest label `sanitize`, and the `sanitize_tests` target
# (top-level CMakeLists.txt) builds it. Such a program may link only lintel_graph, lintel_io,
# lintel_batch and lintel_test_support, so the subset builds without the detection families.
function(lintel_sanitize_subset target)
  set_property(GLOBAL APPEND PROPERTY LINTEL_SANITIZE_TARGETS ${target})
endfunction()

# Temporary folders, probe pipelines and file helpers shared by every test program.
add_library(lintel_test_support STATIC helpers.cpp)
target_link_libraries(lintel_test_support PUBLIC lintel_graph PRIVATE lintel_warnings)

# The framework in process: loader, validator, executor (sanitizer subset).
add_executable(lintel_tests
  test_loader.cpp
  test_validator.cpp
  test_executor.cpp)
target_link_libraries(lintel_tests PRIVATE lintel_test_support lintel_graph lintel_warnings
                                           nlohmann_json::nlohmann_json GTest::gtest_main)
gtest_discover_tests(lintel_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS sanitize)
lintel_sanitize_subset(lintel_tests)

# The lintel program's commands, run as a child process.
add_executable(lintel_cli_tests test_cli.cpp)
target_link_libraries(lintel_cli_tests PRIVATE lintel_test_support lintel_graph lintel_warnings
                                               nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(lintel_cli_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_cli_tests lintel)
gtest_discover_tests(lintel_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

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
# The ROS 1 adapter (docs/ros.md), when it is built: bags as input (ros_run), the bag writer,
# the broken-bag fixtures and the bag reader (ros).
if(LINTEL_HAVE_ROS)
  add_subdirectory(ros_run)
  add_subdirectory(ros)
endif()
# The ROS 1 adapter's outputs (tests/ros_publish/): markers, lintel_msgs, the bag sink.
if(LINTEL_HAVE_ROS)
  add_subdirectory(ros_publish)
endif()
# learn/ (Python): unit tests and the training smoke test.
add_subdirectory(learn)
# Hand-eye calibration tests (tests/calibration/), when the calibration library is present.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/calibration/CMakeLists.txt AND TARGET lintel_calibration)
  add_subdirectory(calibration)
endif()
