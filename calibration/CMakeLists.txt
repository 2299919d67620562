# Hand-eye (camera-arm) calibration library (lintel_calibration): board layouts, AprilTag
# board detection (groundtruth::TagDetector over libapriltag), robot pose files, degenerate-data checks, OpenCV closed-form
# starts and the Ceres joint refinement with covariance. Ceres and OpenCV stay private: the
# headers include only Eigen.
add_library(lintel_calibration
  types.cpp
  board.cpp
  robot_poses.cpp
  detect.cpp
  checks.cpp
  initial.cpp
  refine.cpp
  calibrate.cpp
  synthetic.cpp
  config.cpp
  output.cpp
  monte_carlo.cpp)
target_include_directories(lintel_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lintel_calibration SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lintel_calibration
  PUBLIC Eigen3::Eigen
  PRIVATE lintel_groundtruth lintel_graph Ceres::ceres yaml-cpp ${OpenCV_LIBS} lintel_warnings)
