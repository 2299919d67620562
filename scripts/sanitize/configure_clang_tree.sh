#!/usr/bin/env bash
# Configures (clang and libclang-rt-14-dev installed) the one clang tree that serves the fuzz targets (scripts/ci_fuzz.sh) and the
# sanitizer subset (scripts/ci_sanitize.sh): -DLINTEL_FUZZ=ON gives every object coverage
# instrumentation plus ASan + UBSan (CMakeLists.txt), the tests are configured so that the
# subset's programs (ctest label `sanitize`) can be built, the benchmarks are not. Neither
# script builds anything else of the tree: the detection families are never compiled here.
#   bash scripts/sanitize/configure_clang_tree.sh BUILD_DIR
set -euo pipefail
build=${1:?build folder}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O1: the optimisation level the sanitizers are meant for (fast enough, exact stack traces) and
# quicker to compile than RelWithDebInfo's -O2; line tables come from LINTEL_FUZZ's flags.
CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -DNDEBUG" -DLINTEL_FUZZ=ON \
  -DLINTEL_BUILD_TESTS=ON -DLINTEL_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
