#!/usr/bin/env bash
# ASan + UBSan runs of the test suite (docs/robustness.md).
#
#   bash scripts/ci_sanitize.sh          # the subset (CI step)
#   bash scripts/ci_sanitize.sh --full   # the whole suite (before resolving an issue that
#                                        # touches memory-heavy code; ~75 min cold)
#
# Subset: the code that reads untrusted input and the code that runs everything else, in the
# clang tree the fuzz targets use (build-fuzz/, scripts/sanitize/configure_clang_tree.sh; every
# object there has ASan + UBSan, UB aborts). It builds only the `sanitize_tests` target, the test
# programs with the ctest label `sanitize` (tests/CMakeLists.txt, lintel_sanitize_subset):
# lintel_graph (loader, validator, executor, framework faults, the custom-node example),
# lintel_io (dataset, PCD and image readers, sources and sinks, the fuzz-finding regressions)
# and lintel_batch (runner, manifest, merge, in process), and runs them with `ctest -L sanitize`.
#
# Full: a separate gcc RelWithDebInfo tree (build-asan/, -DLINTEL_SANITIZE=ON on every target),
# everything but the benchmarks, and the complete ctest suite.
#
# Both stop at the first report. Leak detection is on; known leaks inside third-party libraries
# we link but do not build (Debian's PCL/VTK/TBB/OpenCV) are listed with their reason in
# scripts/sanitize/lsan.supp (empty).
#
# Environment: LINTEL_FUZZ_BUILD (subset tree, default build-fuzz), LINTEL_ASAN_BUILD (full tree,
# default build-asan), LINTEL_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
# As in scripts/setup.sh: a fresh clone anywhere reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
root=$(pwd)
jobs=${LINTEL_JOBS:-2}
mode=subset
case "${1:-}" in
  "") ;;
  --full) mode=full ;;
  *) echo "usage: scripts/ci_sanitize.sh [--full]" >&2; exit 2 ;;
esac
start=$(date +%s)

asan_options="halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1:print_summary=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitize/lsan.supp:print_suppressions=0"

if [ "$mode" = subset ]; then
  build=${LINTEL_FUZZ_BUILD:-build-fuzz}
  bash scripts/install_packages.sh clang libclang-rt-14-dev
  bash scripts/sanitize/configure_clang_tree.sh "$build"
  cmake --build "$build" -j"$jobs" --target sanitize_tests
  built=$(date +%s)
  export ASAN_OPTIONS="$asan_options"
  ctest --test-dir "$build" -L sanitize --no-tests=error --output-on-failure -j"$jobs" \
    --timeout 900
else
  build=${LINTEL_ASAN_BUILD:-build-asan}
  launcher=()
  if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
  CC=gcc CXX=g++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLINTEL_SANITIZE=ON \
    -DLINTEL_BUILD_BENCH=OFF -DLINTEL_FUZZ=OFF "${launcher[@]}" >/dev/null
  cmake --build "$build" -j"$jobs"
  built=$(date +%s)
  # alloc_dealloc_mismatch=0: Debian's PCL is built as C++14 and exports
  # -DEIGEN_HAS_CXX17_OVERALIGN=0, so its classes with Eigen members (SampleConsensusModel*, ...)
  # get Eigen's class-specific operator new (aligned_malloc = malloc here) inside libpcl, while
  # lintel's C++20 code, where the deleting destructors are instantiated, has Eigen's C++17 path
  # and frees them with the global operator delete. ASan reports "malloc vs operator delete" on
  # every SACSegmentation / ProjectInliers destruction (tests PclBaseline.*, DoorTracker*). At
  # run time both ends are malloc/free (EIGEN_MALLOC_ALREADY_ALIGNED: x86-64 glibc, SSE
  # alignment), so it is harmless here; it would not be with AVX's 32-byte alignment. The
  # subset does not construct these objects and keeps the check on. docs/robustness.md.
  export ASAN_OPTIONS="$asan_options:alloc_dealloc_mismatch=0"
  # Each test gets its own timeout; the sanitizer makes everything 2-4x slower than Release.
  ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 900
fi
end=$(date +%s)
echo "ci_sanitize ($mode): build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
