# Hand-eye calibration (calibration/): calibrate() on 10/20/40 synthetic views.
add_executable(bench_calibration bench_calibration.cpp)
target_link_libraries(bench_calibration PRIVATE lintel_calibration lintel_warnings benchmark::benchmark)
set_target_properties(bench_calibration PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
