# The 2D image stage (nodes/image/, DRC poster section A) against a straightforward OpenCV
# script of the same steps, on a simulated 640x480 stereo left image.
add_executable(bench_image bench_image.cpp)
target_compile_definitions(bench_image PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_image PRIVATE lintel_nodes lintel_sim lintel_graph lintel_warnings
                                          benchmark::benchmark)
set_target_properties(bench_image PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
