#!/bin/bash
# One shard of a lintel batch per Slurm array task (docs/cluster.md). Copy this file, adapt
# the #SBATCH lines to your cluster, and submit it with the number of shards as the array:
#
#   sbatch --array=0-7 lintel_array.sbatch PIPELINE INPUTS OUT [extra lintel batch options]
#   # after all tasks ended (or: sbatch --dependency=afterok:JOBID ...):
#   lintel batch-merge OUT --out OUT
#
# INPUTS and OUT must be on a file system every node sees. Task I runs
#   lintel batch PIPELINE --inputs INPUTS --out OUT --shard I/N --jobs $SLURM_CPUS_PER_TASK
# and writes OUT/<item>/ for its items plus OUT/manifest.shard-I-of-N.json. A task that is
# killed or pre-empted resumes where it stopped when resubmitted (sbatch --array=I ...).
#SBATCH --job-name=lintel-batch
#SBATCH --cpus-per-task=2
#SBATCH --output=lintel-batch-%A_%a.log
#SBATCH --requeue
set -euo pipefail

if [ "$#" -lt 3 ]; then
  echo "usage: sbatch --array=0-(N-1) $0 PIPELINE INPUTS OUT [lintel batch options]" >&2
  exit 2
fi
pipeline="$1"
inputs="$2"
out="$3"
shift 3

: "${SLURM_ARRAY_TASK_ID:?submit as a job array: sbatch --array=0-(N-1) ...}"
# The shard count is the number of array tasks: --array=0-7 gives shards 0/8 .. 7/8. When
# resubmitting single tasks (--array=7) set LINTEL_SHARDS=8, as Slurm then counts one task.
count="${LINTEL_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}}"
lintel="${LINTEL:-lintel}"
jobs="${SLURM_CPUS_PER_TASK:-1}"

echo "lintel batch shard ${SLURM_ARRAY_TASK_ID}/${count} on $(hostname) with ${jobs} job(s)" >&2
exec "$lintel" batch "$pipeline" --inputs "$inputs" --out "$out" \
  --shard "${SLURM_ARRAY_TASK_ID}/${count}" --jobs "$jobs" "$@"
