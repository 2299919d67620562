# RGB-D door measurement (nodes/fusion/door_measurement.cpp) against the straightforward PCL
# chain it replaces, on a ray-cast 640x480 door scene (tests/fusion/rgbd_fixtures.cpp), same
# process, single-threaded.
add_executable(bench_fusion bench_fusion.cpp ${PROJECT_SOURCE_DIR}/tests/fusion/rgbd_fixtures.cpp)
target_include_directories(bench_fusion PRIVATE ${PROJECT_SOURCE_DIR})
target_include_directories(bench_fusion SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_fusion PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_fusion PRIVATE lintel_nodes lintel_graph lintel_warnings benchmark::benchmark
                                           ${PCL_LIBRARIES})
set_target_properties(bench_fusion PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
