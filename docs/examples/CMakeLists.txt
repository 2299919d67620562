# Small runnable examples (built and run as tests so they stay correct; sanitizer subset).
if(LINTEL_BUILD_TESTS)
  add_executable(example_custom_node custom_node.cpp)
  target_link_libraries(example_custom_node PRIVATE lintel_graph lintel_warnings)
  add_test(NAME example_custom_node COMMAND example_custom_node)
  set_tests_properties(example_custom_node PROPERTIES LABELS sanitize)
  set_property(GLOBAL APPEND PROPERTY LINTEL_SANITIZE_TARGETS example_custom_node)
endif()
