# YOLOv8 output decoding + class-wise NMS (nodes/detect/yolo_decode.*) against a straightforward
# OpenCV loop (cv::transpose, cv::minMaxLoc per anchor, cv::dnn::NMSBoxes).
add_executable(bench_detect bench_detect.cpp)
target_link_libraries(bench_detect PRIVATE lintel_nodes lintel_graph lintel_warnings benchmark::benchmark)
set_target_properties(bench_detect PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
