# Batch runs (docs/batch.md): items, manifest, runner and merge; the bench links it too.
add_library(lintel_batch STATIC batch_items.cpp batch_manifest.cpp batch_run.cpp batch_merge.cpp)
target_include_directories(lintel_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lintel_batch PUBLIC lintel_graph nlohmann_json::nlohmann_json TBB::tbb PRIVATE lintel_warnings)

add_executable(lintel main.cpp commands.cpp commands_batch.cpp commands_data.cpp commands_calibrate.cpp commands_groundtruth.cpp node_reference.cpp)
target_link_libraries(lintel PRIVATE lintel_batch lintel_calibration lintel_sim lintel_groundtruth lintel_nodes lintel_graph lintel_warnings CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(lintel PRIVATE LINTEL_VERSION="${PROJECT_VERSION}"
                                          LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The binary lands at the top of the build folder: build/lintel
set_target_properties(lintel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# The ROS 1 adapter (docs/ros.md), when it is built: `lintel sim --bag`, `lintel run --input x.bag`.
# lintel_ros exports LINTEL_WITH_ROS, which the commands test for.
if(TARGET lintel_ros)
  target_link_libraries(lintel PRIVATE lintel_ros)
endif()
