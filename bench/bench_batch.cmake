# lintel batch throughput, --jobs 1 against --jobs 2 (docs/benchmarks.md, docs/batch.md).
add_executable(bench_batch bench_batch.cpp)
target_compile_definitions(bench_batch PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_batch PRIVATE lintel_batch lintel_nodes lintel_sim lintel_graph lintel_warnings
                                          benchmark::benchmark)
set_target_properties(bench_batch PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
