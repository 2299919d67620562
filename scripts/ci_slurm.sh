#!/usr/bin/env bash
# CI step: lintel batch on a real scheduler. Starts a single-node Slurm cluster on this
# machine (munged, slurmctld, slurmd; scripts/slurm/start_cluster.sh), simulates a few short
# datasets, runs `lintel batch` as a two-task job array (scripts/slurm/lintel_array.sbatch,
# one shard per task), merges the shard manifests with `lintel batch-merge`, runs the same
# batch locally without shards, and checks the merged results equal the local ones byte for
# byte. Stops the daemons at the end, also on failure. Run as root on Debian (installs
# slurm-wlm and munge when missing):
#   bash scripts/ci_slurm.sh            # uses build/lintel; LINTEL=path overrides
set -euo pipefail
cd "$(dirname "$0")/.."
repo="$(pwd)"
started_at=$(date +%s)

fail() { echo "ci_slurm: FAILED: $*" >&2; exit 1; }
if [ "$(id -u)" -ne 0 ]; then
  # munged, slurmctld and slurmd need root.
  command -v sudo >/dev/null 2>&1 || fail "run as root (it starts munged, slurmctld and slurmd)"
  exec sudo -E bash "$0" "$@"
fi
lintel="$(realpath "${LINTEL:-build/lintel}" 2>/dev/null || true)"
[ -x "$lintel" ] || fail "no lintel binary at ${LINTEL:-build/lintel}: build first (scripts/setup.sh) or set LINTEL"

work="$(mktemp -d /tmp/lintel-ci-slurm.XXXXXX)"
state="$work/slurm"
cleanup() {
  local rc=$?
  bash "$repo/scripts/slurm/stop_cluster.sh" "$state" || true
  if [ "$rc" -eq 0 ]; then rm -rf "$work"; else echo "ci_slurm: files kept in $work" >&2; fi
}
trap cleanup EXIT

bash scripts/slurm/start_cluster.sh "$state" || fail "the Slurm cluster did not start"
export SLURM_CONF="$state/slurm.conf"

# Four short sequences: the default corridor (two noise seeds) and two wheelchair scenarios.
data="$work/datasets"
mkdir -p "$data"
frames="${LINTEL_CI_SLURM_FRAMES:-6}"
"$lintel" sim sim/scenarios/default.yaml --out "$data/corridor_seed1" --frames "$frames" --seed 1 -q
"$lintel" sim sim/scenarios/default.yaml --out "$data/corridor_seed2" --frames "$frames" --seed 2 -q
"$lintel" sim sim/scenarios/wheelchair_ajar_door.yaml --out "$data/wheelchair_ajar" --frames "$frames" -q
"$lintel" sim sim/scenarios/wheelchair_table1_two_doors_open.yaml --out "$data/wheelchair_two_doors" --frames "$frames" -q

pipeline="$repo/pipelines/wheelchair_kinect.yaml"
shards="$work/shards"
echo "ci_slurm: submitting a 2-task job array" >&2
export LINTEL="$lintel"
if ! sbatch --array=0-1 --wait --output="$work/slurm-%A_%a.log" --cpus-per-task=1 \
    scripts/slurm/lintel_array.sbatch "$pipeline" "$data" "$shards" --quiet; then
  cat "$work"/slurm-*.log >&2 || true
  fail "the job array did not succeed (task logs above)"
fi
cat "$work"/slurm-*.log >&2
for i in 0 1; do
  [ -s "$shards/manifest.shard-$i-of-2.json" ] || fail "shard $i/2 wrote no manifest"
done

"$lintel" batch-merge "$shards" --out "$shards" || fail "lintel batch-merge failed"
"$lintel" batch "$pipeline" --inputs "$data" --out "$work/local" --jobs 2 --quiet ||
  fail "the local lintel batch failed"

# The same items, and every output file identical.
if ! diff -r -x 'manifest*' -x '.tmp' -x '.lock*' "$shards" "$work/local" >&2; then
  fail "the merged Slurm results differ from the local run"
fi
items=$(find "$work/local" -mindepth 2 -name results.jsonl | wc -l)
[ "$items" -eq 4 ] || fail "expected 4 results files, found $items"
lines=$(cat "$work"/local/*/results.jsonl | wc -l)
[ "$lines" -eq $((4 * frames)) ] || fail "expected $((4 * frames)) results lines, found $lines"
echo "ci_slurm: ok: 4 items, $lines frames; Slurm job array + batch-merge == local run" \
     "($(($(date +%s) - started_at)) s)" >&2
