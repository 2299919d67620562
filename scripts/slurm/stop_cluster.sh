#!/usr/bin/env bash
# Stops the single-node cluster of scripts/slurm/start_cluster.sh: slurmd and slurmctld by
# the pid files in STATE_DIR, then munged if start_cluster started it (munged.pid).
#   bash scripts/slurm/stop_cluster.sh [STATE_DIR]
set -uo pipefail

state="${1:-/tmp/lintel-slurm}"
stop_pid_file() {
  local file="$1"
  [ -s "$file" ] || return 0
  local pid
  pid="$(cat "$file")"
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid" 2>/dev/null
  fi
  rm -f "$file"
}
stop_pid_file "$state/run/slurmd.pid"
stop_pid_file "$state/run/slurmctld.pid"
if [ -f "$state/run/munged.started" ]; then
  stop_pid_file /run/munge/munged.pid
  rm -f "$state/run/munged.started"
fi
