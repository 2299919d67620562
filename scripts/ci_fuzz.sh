#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang and runs each for a bounded time (CI step).
# Needs clang and its runtime (clang, libclang-rt-14-dev; installed when missing).
#
# Each target starts from a copy of its seed corpus (fuzz/corpus/<target>/), so the repository
# stays clean; new inputs it finds go to the copy. Any crash, sanitizer report, leak, timeout or
# out-of-memory fails the step; the input that caused it is kept under $out/artifacts/ and its
# path printed (reproduce: <build>/fuzz/<target> <input>).
#
# Environment: LINTEL_FUZZ_BUILD (default build-fuzz), LINTEL_FUZZ_SECONDS (per target, default
# 25), LINTEL_FUZZ_OUT (corpus copies and artifacts, default $build/fuzz-run), LINTEL_JOBS (2),
# LINTEL_FUZZ_TARGETS (space-separated subset; default all that were built), LINTEL_FUZZ_SEED
# (libFuzzer -seed, default 1: CI replays the same mutation sequence, so a clean run stays clean
# for the same code and corpus; 0 = a random seed, for searching).
set -euo pipefail
cd "$(dirname "$0")/.."
# As in scripts/setup.sh: a fresh clone anywhere reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(pwd)}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
build=${LINTEL_FUZZ_BUILD:-build-fuzz}
seconds=${LINTEL_FUZZ_SECONDS:-25}
jobs=${LINTEL_JOBS:-2}
seed=${LINTEL_FUZZ_SEED:-1}
out=${LINTEL_FUZZ_OUT:-$build/fuzz-run}
start=$(date +%s)
bash scripts/install_packages.sh clang libclang-rt-14-dev

# The same clang tree as the sanitizer subset (scripts/ci_sanitize.sh): what one built, the
# other reuses.
bash scripts/sanitize/configure_clang_tree.sh "$build"
cmake --build "$build" -j"$jobs" --target fuzz_all
built=$(date +%s)

targets=${LINTEL_FUZZ_TARGETS:-}
if [ -z "$targets" ]; then
  for exe in "$build"/fuzz/fuzz_*; do
    [ -x "$exe" ] && [ -f "$exe" ] && targets+=" $(basename "$exe")"
  done
fi

rm -rf "$out"
mkdir -p "$out/artifacts"
# The targets write each input to a scratch file (fuzz/fuzz_util.hpp): keep that in memory.
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
failed=()
summary=()
for target in $targets; do
  corpus="$out/corpus/$target"
  mkdir -p "$corpus" "$out/artifacts/$target"
  if [ -d "fuzz/corpus/$target" ]; then cp -r "fuzz/corpus/$target/." "$corpus/"; fi
  log="$out/$target.log"
  echo "== $target: ${seconds} s"
  set +e
  "$build/fuzz/$target" "$corpus" -max_total_time="$seconds" -seed="$seed" -rss_limit_mb=2048 -timeout=10 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$out/artifacts/$target/" \
    >"$log" 2>&1
  status=$?
  set -e
  execs=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}' | tail -1)
  cov=$(grep -E '#[0-9]+.*cov:' "$log" | tail -1 | sed -E 's/.*cov: ([0-9]+).*/\1/')
  summary+=("$target: ${execs:-?} executions, coverage ${cov:-?} edges, corpus $(ls "$corpus" | wc -l) files, exit $status")
  if [ "$status" -ne 0 ]; then
    failed+=("$target")
    echo "!! $target failed (exit $status); last lines of $log:"
    tail -40 "$log"
    for artifact in "$out/artifacts/$target"/*; do
      [ -e "$artifact" ] && echo "!! crashing input: $(realpath "$artifact")"
    done
  fi
done
end=$(date +%s)
echo "== ci_fuzz summary (build $((built - start)) s, fuzzing $((end - built)) s)"
printf '   %s\n' "${summary[@]}"
if [ ${#failed[@]} -gt 0 ]; then
  # LINTEL_FUZZ_FINDINGS=report lists the findings and their inputs without failing, for long
  # search runs by hand; .ci/run never sets it, so a finding fails CI.
  if [ "${LINTEL_FUZZ_FINDINGS:-fail}" = report ]; then
    echo "ci_fuzz: findings (reported, not fatal): ${failed[*]}"
    exit 0
  fi
  echo "ci_fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "ci_fuzz: all targets clean"
