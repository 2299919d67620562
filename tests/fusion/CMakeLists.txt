# Unit and end-to-end tests of the fusion family (nodes/fusion/): every test_*.cpp in this folder, plus
# the *_fixtures.cpp helpers beside them, in one program.
file(GLOB lintel_fusion_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*_fixtures.cpp)
if(NOT lintel_fusion_test_sources)
  return()
endif()
add_executable(lintel_fusion_tests ${lintel_fusion_test_sources})
target_compile_definitions(lintel_fusion_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_fusion_tests lintel)
target_link_libraries(lintel_fusion_tests PRIVATE lintel_node_test_utils lintel_node_registry_all lintel_nodes lintel_sim lintel_groundtruth lintel_test_support
                                                lintel_graph GTest::gtest_main
                                                nlohmann_json::nlohmann_json lintel_warnings)
gtest_discover_tests(lintel_fusion_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
