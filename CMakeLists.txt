cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian's VTK (pulled in by pcl_io) needs the MPI::MPI_C target.
project(lintel VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(LINTEL_WERROR "Treat warnings as errors (CI)" OFF)
option(LINTEL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LINTEL_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(LINTEL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LINTEL_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(LINTEL_ROS "Build the ROS 1 adapter (ros/) when Debian's ROS 1 packages are installed" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# lld links the test programs (PCL, VTK, OpenCV, Ceres) in 1-2 s where ld.bfd takes 15-35 s;
# scripts/setup.sh installs it. docs/ci.md has the measurement.
option(LINTEL_LLD "Link with lld when it is installed" ON)
find_program(LINTEL_LD_LLD ld.lld)
if(LINTEL_LLD AND LINTEL_LD_LLD)
  add_link_options(-fuse-ld=lld)
endif()

add_library(lintel_warnings INTERFACE)
target_compile_options(lintel_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
                                                  -Wnon-virtual-dtor)
if(LINTEL_WERROR)
  target_compile_options(lintel_warnings INTERFACE -Werror)
endif()
if(LINTEL_SANITIZE)
  # UB aborts the test instead of printing and going on. The vptr check is off: oneTBB
  # 2021.8's flow-graph tasks downcast `this` after running their own destructor
  # (_flow_graph_impl.h, destruct_and_deallocate), which that check reports on every task.
  set(LINTEL_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize=vptr
                            -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${LINTEL_SANITIZE_FLAGS})
  add_link_options(${LINTEL_SANITIZE_FLAGS})
  # Eigen stops trusting malloc's alignment under ASan (Memory.h checks __SANITIZE_ADDRESS__)
  # and switches to its own aligned malloc/free; Debian's PCL, built without ASan, allocates
  # with plain malloc, so an Eigen vector PCL creates and we free would be freed the wrong way.
  # Keep the same allocator on both sides of the library boundary.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
if(LINTEL_FUZZ)
  # libFuzzer targets (fuzz/) and the sanitizer subset's tests (scripts/ci_sanitize.sh):
  # everything in this build gets coverage instrumentation plus ASan/UBSan; only the fuzz
  # executables link the libFuzzer driver (-fsanitize=fuzzer).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "LINTEL_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  # Line tables are what the sanitizers' stack traces need, at a fraction of -g's compile time.
  set(LINTEL_FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr -Wno-unknown-warning-option
                        -fno-sanitize-recover=undefined -fno-omit-frame-pointer -gline-tables-only)
  add_compile_options(${LINTEL_FUZZ_FLAGS})
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PCL REQUIRED COMPONENTS common io filters search kdtree octree features sample_consensus segmentation surface)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)
find_package(apriltag REQUIRED)
find_package(Ceres REQUIRED)

if(LINTEL_BUILD_TESTS)
  enable_testing()
endif()

# ROS 1 (docs/ros.md): optional. The core builds and passes its tests without it; ros/ is built
# only when Debian's roscpp, rosbag, tf2 and cv_bridge are installed. Their CMake configs run
# Python through pluginlib, so Debian's interpreter is named when another comes first on PATH.
set(LINTEL_HAVE_ROS OFF)
if(LINTEL_ROS AND NOT LINTEL_FUZZ AND NOT LINTEL_SANITIZE)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for ROS's CMake configs")
  endif()
  find_package(roscpp CONFIG QUIET)
  find_package(rosbag CONFIG QUIET)
  find_package(cv_bridge CONFIG QUIET)
  find_library(LINTEL_TF2_LIBRARY tf2)
  find_library(LINTEL_CV_BRIDGE_LIBRARY cv_bridge)
  if(roscpp_FOUND AND rosbag_FOUND AND cv_bridge_FOUND AND LINTEL_TF2_LIBRARY AND LINTEL_CV_BRIDGE_LIBRARY)
    set(LINTEL_HAVE_ROS ON)
    message(STATUS "lintel: ROS 1 found (roscpp ${roscpp_VERSION}): building ros/")
  else()
    message(STATUS "lintel: ROS 1 not found: ros/ is not built (scripts/setup.sh --ros installs it)")
  endif()
endif()

add_subdirectory(graph)
add_subdirectory(nodes)
add_subdirectory(sim)
add_subdirectory(groundtruth)
if(LINTEL_HAVE_ROS)
  add_subdirectory(ros)
endif()
# Ceres hand-eye calibration (calibration/); the lintel program links it.
if(EXISTS ${PROJECT_SOURCE_DIR}/calibration/CMakeLists.txt)
  add_subdirectory(calibration)
endif()
add_subdirectory(apps/lintel)
add_subdirectory(apps/example_data)
add_subdirectory(docs/examples)
if(LINTEL_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LINTEL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  # The sanitizer subset's test programs (tests/CMakeLists.txt, lintel_sanitize_subset; ctest
  # label `sanitize`), built in the clang fuzz tree by scripts/ci_sanitize.sh.
  get_property(sanitize_targets GLOBAL PROPERTY LINTEL_SANITIZE_TARGETS)
  add_custom_target(sanitize_tests DEPENDS ${sanitize_targets})
endif()
if(LINTEL_BUILD_BENCH)
  # Built on request only (`cmake --build build --target bench_all` or one bench_* target,
  # docs/benchmarks.md): the test suite and the demo do not run them.
  find_package(benchmark REQUIRED)
  add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()
