# libFuzzer targets (configure with clang and -DLINTEL_FUZZ=ON; scripts/ci_fuzz.sh runs them).
# The targets link lintel_io (the readers) and compile the few other reader sources they
# exercise, so a fuzz build does not build the detection families with clang. The same build
# tree serves the sanitizer subset (scripts/ci_sanitize.sh). Seed corpora: fuzz/corpus/<target>/.
set(src ${PROJECT_SOURCE_DIR})

function(lintel_fuzz_target name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS;PCL" ${ARGN})
  add_executable(${name} ${name}.cpp ${F_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  if(F_PCL)
    target_include_directories(${name} SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(${name} PRIVATE ${PCL_DEFINITIONS})
  endif()
  target_link_libraries(${name} PRIVATE lintel_graph ${F_LIBS} lintel_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND LINTEL_FUZZ_TARGETS ${name})
  set(LINTEL_FUZZ_TARGETS ${LINTEL_FUZZ_TARGETS} PARENT_SCOPE)
endfunction()

lintel_fuzz_target(fuzz_pipeline)
lintel_fuzz_target(fuzz_pcd
  LIBS lintel_io ${PCL_LIBRARIES} Eigen3::Eigen
  PCL ON)
lintel_fuzz_target(fuzz_dataset
  SOURCES ${src}/groundtruth/truth.cpp
  LIBS lintel_io yaml-cpp nlohmann_json::nlohmann_json Eigen3::Eigen)
lintel_fuzz_target(fuzz_calibration
  SOURCES ${src}/calibration/robot_poses.cpp ${src}/calibration/board.cpp
          ${src}/calibration/types.cpp
  LIBS yaml-cpp Eigen3::Eigen)
# The YOLO / JSON box-file reader of nodes/detect (parse_box_text), when present.
if(EXISTS ${src}/nodes/detect/box_file.cpp AND EXISTS ${src}/nodes/detect/box_file.hpp)
  lintel_fuzz_target(fuzz_box_file
    SOURCES ${src}/nodes/detect/box_file.cpp
    LIBS lintel_io nlohmann_json::nlohmann_json Eigen3::Eigen)
endif()

add_custom_target(fuzz_all DEPENDS ${LINTEL_FUZZ_TARGETS})
