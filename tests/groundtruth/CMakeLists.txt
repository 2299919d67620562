# Evaluation and converter tests (lintel_groundtruth) with hand-made ground truth, plus real
# DoorDetect images from ../shared/data.
add_executable(lintel_groundtruth_tests
  gt_test_support.cpp
  test_doorway_eval.cpp
  test_door_eval.cpp
  test_handle_eval.cpp
  test_box_eval.cpp
  test_track_eval.cpp
  test_eval_errors.cpp
  test_eval_suite.cpp
  convert_test_support.cpp
  test_convert.cpp
  test_convert_pose.cpp
  test_convert_tum.cpp
  test_convert_record3d.cpp
  test_report.cpp
  test_tag_detector.cpp
  test_tag_subpixel.cpp
  test_door_layout.cpp
  test_tag_door_sim.cpp)
target_include_directories(lintel_groundtruth_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_groundtruth_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_groundtruth_tests lintel)  # the CLI path of test_track_eval.cpp
target_link_libraries(lintel_groundtruth_tests PRIVATE lintel_groundtruth lintel_nodes lintel_sim
                      lintel_test_support nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                      GTest::gtest_main lintel_warnings)
gtest_discover_tests(lintel_groundtruth_tests DISCOVERY_TIMEOUT 60)
