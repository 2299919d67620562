# The framework: knows nothing about doors, sensors or PCL.
add_library(lintel_graph
  atomic_file.cpp
  diagnostics.cpp
  executor.cpp
  loader.cpp
  node.cpp
  probe_nodes.cpp
  registry.cpp
  report.cpp
  testing.cpp
  validator.cpp)
target_include_directories(lintel_graph PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lintel_graph PUBLIC yaml-cpp TBB::tbb PRIVATE lintel_warnings nlohmann_json::nlohmann_json)
