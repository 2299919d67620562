# Evaluation library (lintel_groundtruth): reads groundtruth.json and YOLO label folders,
# scores results JSON Lines with the papers' own metrics (docs/evaluation.md), and converts
# real recordings into dataset folders. No PCL here: it reuses the dataset reader of
# lintel_nodes and OpenCV's image codecs.
add_library(lintel_groundtruth
  truth.cpp
  predictions.cpp
  geometry.cpp
  doorway_eval.cpp
  door_eval.cpp
  handle_eval.cpp
  box_truth.cpp
  box_eval.cpp
  svg_plot.cpp
  report.cpp
  report_plots.cpp
  track_eval.cpp
  track_report.cpp
  eval.cpp
  convert_common.cpp
  convert_images.cpp
  convert_writer.cpp
  convert_depth.cpp
  convert_tum.cpp
  convert_record3d.cpp
  tag_detector.cpp
  tag_subpixel.cpp
  door_layout.cpp
  door_pose.cpp
  tag_groundtruth.cpp
  tag_groundtruth_json.cpp)
target_include_directories(lintel_groundtruth PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_groundtruth SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lintel_groundtruth
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE lintel_nodes yaml-cpp ${OpenCV_LIBS} apriltag::apriltag Ceres::ceres lintel_warnings)
