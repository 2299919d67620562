# Open-doorway detection (nodes/doorway/) against the straightforward PCL implementation of the
# wheelchair paper (nodes/doorway/pcl_baseline.cpp), on a simulated 640x480 Kinect cloud.
add_executable(bench_doorway bench_doorway.cpp)
target_include_directories(bench_doorway SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(bench_doorway PRIVATE ${PCL_DEFINITIONS} LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_doorway PRIVATE lintel_nodes lintel_sim lintel_warnings benchmark::benchmark
                                            ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
set_target_properties(bench_doorway PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
