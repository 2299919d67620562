add_executable(bench_graph bench_graph.cpp)
target_link_libraries(bench_graph PRIVATE lintel_graph lintel_warnings benchmark::benchmark)
set_target_properties(bench_graph PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(bench_sim bench_sim.cpp)
target_compile_definitions(bench_sim PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_sim PRIVATE lintel_sim lintel_warnings benchmark::benchmark TBB::tbb)
set_target_properties(bench_sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Method benchmarks against straightforward PCL/OpenCV baselines (same process).
foreach(name bench_laser bench_doorway bench_cloud bench_image bench_stereo bench_calibration bench_tags
             bench_fusion bench_detect bench_handle_net bench_batch bench_soak)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
    include(${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
  endif()
endforeach()

# Every benchmark program of this folder (the folder is EXCLUDE_FROM_ALL).
get_property(lintel_bench_targets DIRECTORY PROPERTY BUILDSYSTEM_TARGETS)
add_custom_target(bench_all DEPENDS ${lintel_bench_targets})
