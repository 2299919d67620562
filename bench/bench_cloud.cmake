# Generic cloud nodes (nodes/cloud/) against the straightforward PCL calls they replace, on
# synthetic clouds with Kinect-class noise (same process, single-threaded).
add_executable(bench_cloud bench_cloud.cpp)
target_include_directories(bench_cloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_cloud PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(bench_cloud PRIVATE lintel_nodes lintel_graph lintel_warnings benchmark::benchmark
                                          ${PCL_LIBRARIES})
set_target_properties(bench_cloud PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
