#!/usr/bin/env bash
# ASan + UBSan build of the whole test suite (CI step).
#
# Configures a separate RelWithDebInfo build with gcc and -DLINTEL_SANITIZE=ON
# (-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer on every
# target, see CMakeLists.txt), builds everything except the benchmarks, and runs the complete ctest
# suite with the sanitizers set to stop at the first error. Leak detection is on; known leaks inside
# third-party libraries we link but do not build (Debian's PCL/VTK/TBB/OpenCV) are listed with
# their reason in scripts/sanitize/lsan.supp. docs/robustness.md has the runtime on the CI machine.
#
# Environment: LINTEL_ASAN_BUILD (build dir, default build-asan), LINTEL_JOBS (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
build=${LINTEL_ASAN_BUILD:-build-asan}
jobs=${LINTEL_JOBS:-2}
start=$(date +%s)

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
# every SACSegmentation / ProjectInliers destruction (tests PclBaseline.*, DoorTracker*). At run
# time both ends are malloc/free (EIGEN_MALLOC_ALREADY_ALIGNED: x86-64 glibc, SSE alignment), so
# it is harmless here; it would not be with AVX's 32-byte alignment. docs/robustness.md.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=0:strict_string_checks=1:check_initialization_order=1:alloc_dealloc_mismatch=0:print_summary=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:report_error_type=1"
export LSAN_OPTIONS="suppressions=$root/scripts/sanitize/lsan.supp:print_suppressions=0"
# Each test gets its own timeout; the sanitizer makes everything 2-4x slower than Release.
ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 900
end=$(date +%s)
echo "ci_sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
