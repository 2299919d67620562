# Simulator library (lintel_sim): scene model, ray-cast sensor models, dataset writer.
# PCL (for binary PCD writing) and OpenCV (PNG writing) are private to dataset_writer.cpp's
# target; headers under sim/ include neither.
add_library(lintel_sim
  bvh.cpp
  dataset_writer.cpp
  geometry.cpp
  groundtruth.cpp
  image_labels.cpp
  output_folder.cpp
  scenario_yaml.cpp
  scene.cpp
  scene_build.cpp
  scene_yaml.cpp
  sensor_color.cpp
  sensor_depth.cpp
  sensor_laser.cpp
  simulate.cpp
  tag_family.cpp
  trajectory.cpp
  yaml_check.cpp)
target_include_directories(lintel_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_sim SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(lintel_sim PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(lintel_sim
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE lintel_nodes lintel_graph TBB::tbb apriltag::apriltag nlohmann_json::nlohmann_json ${OpenCV_LIBS}
          ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES} lintel_warnings)

# Renders the documentation pictures (docs/images/sim_default_*.png) from a scenario.
add_executable(lintel_sim_pictures tools/sim_pictures.cpp)
target_link_libraries(lintel_sim_pictures PRIVATE lintel_sim lintel_warnings)

# Writes a dataset from a scenario without the CLI: lintel_sim_run SCENARIO OUT [SEED] [FRAMES].
add_executable(lintel_sim_run tools/sim_run.cpp)
target_link_libraries(lintel_sim_run PRIVATE lintel_sim lintel_warnings)
