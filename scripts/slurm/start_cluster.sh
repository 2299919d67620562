#!/usr/bin/env bash
# Starts a single-node Slurm cluster on this machine (munged, slurmctld, slurmd on the local
# host), for trying lintel's job-array script without a real cluster and for CI
# (scripts/ci_slurm.sh). Run as root on Debian. Everything Slurm writes (config, state, logs,
# pid files) goes into one folder, STATE_DIR (default /tmp/lintel-slurm); /etc/slurm is left
# alone: the daemons and the client commands find the config through SLURM_CONF.
#
#   bash scripts/slurm/start_cluster.sh [STATE_DIR]
#   export SLURM_CONF=/tmp/lintel-slurm/slurm.conf      # then sinfo, sbatch, squeue work
#   bash scripts/slurm/stop_cluster.sh [STATE_DIR]
#
# The node is described for containers: processes are tracked by walking /proc
# (proctrack/linuxproc) and tasks are not bound (task/none), so no cgroup file system is
# needed; the daemons talk over 127.0.0.1, so the host name need not resolve. munge's key
# is created when missing (/etc/munge/munge.key, as Debian does).
set -euo pipefail

state="${1:-/tmp/lintel-slurm}"
fail() { echo "start_cluster: error: $*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || fail "run as root (munged and slurmd need it)"
need=()
command -v slurmctld >/dev/null 2>&1 || need+=(slurm-wlm)
command -v munged >/dev/null 2>&1 || need+=(munge)
if [ "${#need[@]}" -gt 0 ]; then
  echo "start_cluster: installing ${need[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

host="$(hostname -s)"
cpus="$(nproc)"
mkdir -p "$state"/{spool/ctld,spool/d,log,run}

# munge: one key shared by every node (here just this one).
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  mungekey --create --keyfile=/etc/munge/munge.key --force
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
fi
mkdir -p /run/munge /var/lib/munge /var/log/munge
chown munge:munge /run/munge /var/lib/munge /var/log/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  runuser -u munge -- /usr/sbin/munged --force || fail "munged did not start (see /var/log/munge/munged.log)"
  touch "$state/run/munged.started"
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
  munge -n | unmunge >/dev/null || fail "munge does not work (see /var/log/munge/munged.log)"
fi

# Real memory as slurmd sees it, so the node is not drained for having less than declared.
memory_mb="$(awk '/MemTotal/ {print int($2 / 1024 * 0.9)}' /proc/meminfo)"
cat >"$state/slurm.conf" <<EOF
# Single-node cluster written by scripts/slurm/start_cluster.sh
ClusterName=lintel
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$state/spool/ctld
SlurmdSpoolDir=$state/spool/d
SlurmctldPidFile=$state/run/slurmctld.pid
SlurmdPidFile=$state/run/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=batch Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$state/slurm.conf"

slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start (see $state/log/slurmctld.log)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start (see $state/log/slurmd.log)"

# Wait until the node is idle (up to 60 s).
for _ in $(seq 120); do
  node_state="$(sinfo -h -N -n "$host" -o '%T' 2>/dev/null || true)"
  [ "$node_state" = "idle" ] && break
  sleep 0.5
done
if [ "$node_state" != "idle" ]; then
  echo "start_cluster: node $host is '${node_state:-not reported}', not idle; last log lines:" >&2
  tail -n 20 "$state/log/slurmctld.log" "$state/log/slurmd.log" >&2 || true
  exit 1
fi
echo "start_cluster: node $host idle ($cpus CPUs); export SLURM_CONF=$SLURM_CONF" >&2
