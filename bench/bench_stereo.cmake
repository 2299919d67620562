# The full stereo stage (nodes/stereo/ + the 2D nodes, DRC poster sections A-C) against a
# straightforward OpenCV version of the same steps, on a simulated 640x480 stereo pair.
add_executable(bench_stereo bench_stereo.cpp)
target_compile_definitions(bench_stereo PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_stereo PRIVATE lintel_nodes lintel_sim lintel_graph lintel_warnings
                                           benchmark::benchmark)
set_target_properties(bench_stereo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
