# Small runnable examples (built and run as tests so they stay correct).
add_executable(example_custom_node custom_node.cpp)
target_link_libraries(example_custom_node PRIVATE lintel_graph lintel_warnings)
if(LINTEL_BUILD_TESTS)
  add_test(NAME example_custom_node COMMAND example_custom_node)
endif()
