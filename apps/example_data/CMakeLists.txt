# `example_data OUT_DIR` writes the bundled example dataset (examples/doorway_scan). Built on
# request only (`cmake --build build --target example_data`, examples/README.md).
add_executable(example_data EXCLUDE_FROM_ALL main.cpp)
target_include_directories(example_data SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(example_data PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(example_data PRIVATE Eigen3::Eigen ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} lintel_warnings)
