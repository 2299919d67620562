# AprilTag detection (groundtruth/tag_detector.hpp over libapriltag) on simulated 640x480 and
# 1280x720 door images, one thread, against OpenCV's aruco module with DICT_APRILTAG_36h11.
add_executable(bench_tags bench_tags.cpp)
target_compile_definitions(bench_tags PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(bench_tags SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(bench_tags PRIVATE lintel_groundtruth lintel_sim lintel_warnings benchmark::benchmark
                                         ${OpenCV_LIBS})
if(TARGET opencv_aruco)
  target_link_libraries(bench_tags PRIVATE opencv_aruco)
  target_compile_definitions(bench_tags PRIVATE LINTEL_HAVE_ARUCO=1)
endif()
set_target_properties(bench_tags PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
