# The 2D image stage (nodes/image/, DRC poster section A) against a straightforward OpenCV
# script of the same steps, on a simulated 640x480 stereo left image.
add_executable(bench_image bench_image.cpp)
target_compile_definitions(bench_image PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_image PRIVATE lintel_nodes lintel_sim lintel_graph lintel_warnings
                                          benchmark::benchmark)
set_target_properties(bench_image PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# pipelines/image_doors.yaml on a 1920x1440 photo: the whole pipeline through the executor (with
# and without the working resolution), the chain's functions, and the OpenCV baseline.
add_executable(bench_image_doors bench_image_doors.cpp)
target_compile_definitions(bench_image_doors PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_image_doors PRIVATE lintel_nodes lintel_sim
                                                lintel_graph lintel_warnings benchmark::benchmark)
set_target_properties(bench_image_doors PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
