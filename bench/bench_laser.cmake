# Laser door + handle detection (nodes/laser) against a straightforward PCL chain.
add_executable(bench_laser bench_laser.cpp)
target_include_directories(bench_laser SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_laser PRIVATE ${PCL_DEFINITIONS} LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_laser PRIVATE lintel_nodes lintel_warnings benchmark::benchmark TBB::tbb
                                          ${PCL_LIBRARIES})
set_target_properties(bench_laser PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
