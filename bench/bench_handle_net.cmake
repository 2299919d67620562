# The handle heat-map network node (detect.handle_heatmap + models/handle_net.onnx) against the
# straightforward OpenCV DNN loop, one simulated 448 x 448 RGB-D frame, single-threaded.
add_executable(bench_handle_net bench_handle_net.cpp)
target_compile_definitions(bench_handle_net PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_handle_net PRIVATE lintel_nodes lintel_graph lintel_sim lintel_warnings
                                               benchmark::benchmark)
set_target_properties(bench_handle_net PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
