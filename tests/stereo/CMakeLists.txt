# Unit tests of the stereo family (nodes/stereo/): disparity on a synthetic rectified pair, the
# 3D edge-line steps (RANSAC, merging), stereo.door_lines on ray-cast point images (width
# gating, collinear merge, diagonal validation), stereo.vote, and pipelines/atlas_stereo.yaml
# end to end (sim -> run -> eval) through the lintel program.
add_executable(lintel_stereo_tests
  stereo_scenes.cpp
  test_disparity.cpp
  test_edge_lines.cpp
  test_door_lines.cpp
  test_vote.cpp
  test_pipeline.cpp)
target_compile_definitions(lintel_stereo_tests PRIVATE LINTEL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                       LINTEL_BINARY="$<TARGET_FILE:lintel>")
add_dependencies(lintel_stereo_tests lintel)
target_link_libraries(lintel_stereo_tests PRIVATE lintel_node_test_utils lintel_node_registry_all lintel_nodes lintel_test_support lintel_graph
                                                  GTest::gtest_main nlohmann_json::nlohmann_json
                                                  lintel_warnings)
gtest_discover_tests(lintel_stereo_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
