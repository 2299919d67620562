#!/usr/bin/env bash
# Installs the Debian packages lintel needs (only those missing; --no-install-recommends)
# and builds the given targets into build/ (Release, ccache). Safe to run again.
#   bash scripts/setup.sh                 # the lintel program only (what scripts/demo.sh runs)
#   bash scripts/setup.sh all             # lintel and the test suite (what scripts/test.sh runs)
#   bash scripts/setup.sh bench_all       # the benchmarks (docs/benchmarks.md)
#   LINTEL_CMAKE_ARGS="-DLINTEL_WERROR=ON" bash scripts/setup.sh all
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
# About 3 min on a fresh machine (docs/ci.md).
bash scripts/install_packages.sh "${packages[@]}"

# Paths under the checkout are hashed relative to it (and the build folder's name is left out),
# so a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
# shellcheck disable=SC2086
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  ${LINTEL_CMAKE_ARGS:-} >/dev/null
started=$(date +%s)
echo "setup: building ${targets[*]} into build/ (a first build takes minutes; later ones reuse" \
     "ccache)" >&2
cmake --build build -j"${LINTEL_JOBS:-2}" --target "${targets[@]}"
echo "setup: built ${targets[*]} in $(($(date +%s) - started)) s" >&2
