# Soak test: a real pipeline over 100,000 simulated frames, peak RSS at checkpoints
# (docs/robustness.md). Not a Google Benchmark: one long run with memory checkpoints.
add_executable(bench_soak bench_soak.cpp)
target_compile_definitions(bench_soak PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_soak PRIVATE lintel_nodes lintel_sim lintel_graph lintel_warnings)
set_target_properties(bench_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
