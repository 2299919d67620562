#!/usr/bin/env bash
# Installs the Debian packages lintel needs (only those missing; --no-install-recommends)
# and builds the given targets into build/ (Release, ccache). Safe to run again.
#   bash scripts/setup.sh                 # the lintel program only (what scripts/demo.sh runs)
#   bash scripts/setup.sh all             # lintel and the test suite (what scripts/test.sh runs)
#   bash scripts/setup.sh bench_all       # the benchmarks (docs/benchmarks.md)
#   LINTEL_CMAKE_ARGS="-DLINTEL_WERROR=ON" bash scripts/setup.sh all
#   LINTEL_ROS=0 bash scripts/setup.sh    # without the optional ROS 1 adapter (docs/ros.md)
set -euo pipefail
cd "$(dirname "$0")/.."
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(lintel); fi

packages=(
  cmake g++ make ccache pkg-config lld
  libeigen3-dev libtbb-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libpcl-dev
  libopencv-dev libapriltag-dev libceres-dev
  libgtest-dev libbenchmark-dev
)
# The optional ROS 1 adapter (docs/ros.md): Debian's ROS 1 libraries and message headers, and the
# command-line tools its tests run (roscore, rosbag, rostopic; iproute2 for the loopback-only
# network namespace). About 106 packages, 45 MB, a minute (shared/ros1.md). CMake builds ros/
# only when it finds them.
ros_packages=(
  libroscpp-dev librosbag-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev
  libtf2-msgs-dev libvisualization-msgs-dev libstd-msgs-dev libpcl-conversions-dev
  libcv-bridge-dev libtf2-dev ros-std-msgs ros-geometry-msgs
  python3-roslaunch python3-rosbag python3-rostopic rosout ros-core
  python3-sensor-msgs python3-visualization-msgs python3-nav-msgs python3-geometry-msgs
  python3-std-msgs python3-tf2-msgs iproute2
)
if [[ ${LINTEL_ROS:-1} != 0 ]]; then packages+=("${ros_packages[@]}"); fi
# About 4 min on a fresh machine (docs/ci.md).
bash scripts/install_packages.sh "${packages[@]}"

# Paths under the checkout are hashed relative to it (and the build folder's name is left out),
# so a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
# shellcheck disable=SC2086
ros_flag=ON
if [[ ${LINTEL_ROS:-1} == 0 ]]; then ros_flag=OFF; fi
# Debian's interpreter for ROS's CMake configs (another python3 may come first on PATH).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  -DLINTEL_ROS=$ros_flag -DPython3_EXECUTABLE=/usr/bin/python3 ${LINTEL_CMAKE_ARGS:-} >/dev/null
started=$(date +%s)
echo "setup: building ${targets[*]} into build/ (a first build takes minutes; later ones reuse" \
     "ccache)" >&2
cmake --build build -j"${LINTEL_JOBS:-2}" --target "${targets[@]}"
echo "setup: built ${targets[*]} in $(($(date +%s) - started)) s" >&2
