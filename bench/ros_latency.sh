#!/usr/bin/env bash
# Latency of `lintel ros` as a live ROS 1 node (docs/benchmarks.md, "ROS 1 live node"): per-frame
# time from an input message's arrival to the publication of its lintel_msgs/Results, and what
# the node does when the input outpaces it (frames dropped, counted in its closing line).
#
#   bash bench/ros_latency.sh [--frames N] [--lintel PATH] [--out DIR] [--only CASE] [--keep]
#     --frames N   frames simulated per scenario (default 50)
#     --lintel     the program (default build/lintel; a build with ROS 1)
#     --out DIR    work folder, logs and figures (default /tmp/lintel-ros-latency)
#     --only CASE  doorway | rgbd | rgbd_onnx (default: all three)
#     --keep       keep the recorded bags (several hundred MB each for the doorway)
#
# Runs itself again inside `unshare -n` (loopback only; roscpp binds every interface), starts
# roscore on 127.0.0.1, and for each case:
#   1. `lintel sim` writes the scenario as a bag (once per run of this script);
#   2. `lintel run PIPELINE --input BAG --profile --threads 2` offline: its frames/s sets the rates;
#   3. twice, at a rate the node keeps up with (min(5 Hz, half the offline frames/s)) and at one
#      that outpaces it (4x the offline frames/s): `lintel ros PIPELINE --max-frames N
#      --threads 2`, `rosbag record` of the input's primary topic and /lintel/results, `rosbag
#      play -r R` of the bag's topics the pipeline reads; then bench/ros_latency.py reads the
#      recording and prints the figures and a Markdown table row ("ROW | ...").
# The node stops by itself after N frames; when frames were dropped it never gets N, so it is
# sent SIGINT a few seconds after the playback ends. Everything started is stopped by its PID;
# every step is bounded by `timeout`.
set -euo pipefail

frames=50
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
lintel=$root/build/lintel
out=/tmp/lintel-ros-latency
only=""
keep=0
args=("$@")
while [[ $# -gt 0 ]]; do
  case $1 in
    --frames) frames=$2; shift 2 ;;
    --lintel) lintel=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --only) only=$2; shift 2 ;;
    --keep) keep=1; shift ;;
    -h | --help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1 (--help)" >&2; exit 2 ;;
  esac
done
if [[ ${LINTEL_IN_NETNS:-} != 1 ]]; then
  exec env LINTEL_IN_NETNS=1 unshare -n bash "$0" "${args[@]}"
fi
ip link set lo up
lintel=$(realpath "$lintel")
py=/usr/bin/python3
analysis=$here/ros_latency.py
mkdir -p "$out"
out=$(realpath "$out")

pids=()
forget() {  # drop a finished PID from the list cleanup() stops
  local keep_pids=() p
  for p in "${pids[@]}"; do [[ $p == "$1" ]] || keep_pids+=("$p"); done
  pids=("${keep_pids[@]}")
}
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  sleep 0.5
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT
# Waits up to $2 seconds for PID $1 to exit; returns 1 if it is still running.
wait_exit() {
  local i
  for ((i = 0; i < $2 * 5; i++)); do
    kill -0 "$1" 2>/dev/null || return 0
    sleep 0.2
  done
  return 1
}

export ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1
export ROS_HOME=$out/ros ROS_LOG_DIR=$out/ros/log

echo "machine: $(nproc) cores; load before: $(cat /proc/loadavg)"
echo "lintel: $lintel ($(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'))"

# The simulated inputs.
door_topics=(/points /odom /tf /tf_static)
rgbd_topics=(/camera/color/image_raw /camera/color/camera_info /camera/depth/image_raw
  /camera/depth/camera_info /odom /tf /tf_static)
simulate() {  # NAME SCENARIO
  if [[ ! -f $out/$1.bag || $(cat "$out/$1.frames" 2>/dev/null) != "$frames" ]]; then
    rm -rf "${out:?}/$1" "$out/$1.bag"
    timeout 600 "$lintel" sim "$root/$2" --out "$out/$1" --bag "$out/$1.bag" --frames "$frames" -q
    echo "$frames" >"$out/$1.frames"
  fi
}
want() { [[ -z $only || $only == "$1" ]]; }
if want doorway; then simulate door sim/scenarios/wheelchair_ajar_door.yaml; fi
if want rgbd || want rgbd_onnx; then simulate rgbd sim/scenarios/thesis_diagonal_view.yaml; fi

roscore -p 11311 >"$out/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  rostopic list >/dev/null 2>&1 && break
  sleep 0.2
done
rostopic list >/dev/null 2>&1 || { echo "FAIL: roscore did not come up"; cat "$out/roscore.log"; exit 1; }

rows=()
# One live run: CASE TAG BAG PRIMARY_TOPIC PLAY_RATE PIPELINE [lintel options...]; the topics to
# play are in the array `play_topics`.
live_run() {
  local name=$1 tag=$2 bag=$3 primary=$4 rate=$5 pipeline=$6
  shift 6
  local d=$out/$name/$tag
  rm -rf "$d"
  mkdir -p "$d"
  echo "== $name, $tag: rosbag play -r $rate (load $(cut -d' ' -f1-3 /proc/loadavg))"
  timeout 300 "$lintel" ros "$pipeline" "$@" --max-frames "$frames" --threads 2 -q \
    >"$d/node.txt" 2>&1 &
  local node=$!
  pids+=($node)
  timeout 300 /usr/lib/rosbag/record -O "$d/recorded.bag" "$primary" /lintel/results \
    >"$d/record.log" 2>&1 &
  local record=$!
  pids+=($record)
  # The node and the recorder subscribe before the bag plays; -d 2 then gives both time to
  # connect to the player's publishers.
  local ready=0
  for _ in $(seq 150); do
    if rostopic info "$primary" 2>/dev/null | grep -q "/lintel" &&
      rostopic info "$primary" 2>/dev/null | grep -q "/record" &&
      rostopic info /lintel/results 2>/dev/null | grep -q "/record"; then
      ready=1
      break
    fi
    sleep 0.2
  done
  [[ $ready == 1 ]] || { echo "FAIL: the node or the recorder did not subscribe"; cat "$d/node.txt"; exit 1; }
  local started=$(date +%s%N)
  timeout 600 /usr/lib/rosbag/play -q -d 2 -r "$rate" "$bag" --topics "${play_topics[@]}" \
    >"$d/play.log" 2>&1 || { echo "FAIL: rosbag play"; cat "$d/play.log"; exit 1; }
  local played_ms=$((($(date +%s%N) - started) / 1000000))
  # All N frames reached the graph: the node stops by itself. Otherwise (frames dropped) stop it.
  local stopped="itself"
  if ! wait_exit "$node" 10; then
    kill -INT "$node" 2>/dev/null || true
    stopped="SIGINT"
  fi
  local status=0
  wait "$node" || status=$?
  forget "$node"
  sleep 1
  kill -INT "$record" 2>/dev/null || true
  wait "$record" 2>/dev/null || true
  forget "$record"
  echo "   play took $((played_ms / 1000)).$(printf %03d $((played_ms % 1000))) s (incl. -d 2);" \
    "node stopped by $stopped, exit $status"
  grep -i "drop\|warn" "$d/record.log" | head -3 || true
  "$py" "$analysis" live "$d/recorded.bag" --input-topic "$primary" --played "$frames" \
    --node-log "$d/node.txt" --offline "$out/$name/offline.jsonl" --name "$name, ${tag/_/ }" \
    --rate "$rate" | tee "$d/figures.txt"
  rows+=("$(grep '^ROW' "$d/figures.txt" | sed 's/^ROW //')")
  [[ $keep == 1 ]] || rm -f "$d/recorded.bag"
}

# A case: offline reference, then the two live rates. CASE BAG PRIMARY PIPELINE [options...]
bench_case() {
  local name=$1 bag=$2 primary=$3 pipeline=$4
  shift 4
  mkdir -p "$out/$name"
  echo "== $name: lintel run $(basename "$pipeline") --input $(basename "$bag") --profile --threads 2"
  timeout 900 "$lintel" run "$pipeline" --input "$bag" "$@" -o "$out/$name/offline.jsonl" \
    --profile --threads 2 -q >"$out/$name/offline.txt" 2>&1 ||
    { echo "FAIL: lintel run"; cat "$out/$name/offline.txt"; exit 1; }
  local offline
  offline=$("$py" "$analysis" offline "$out/$name/offline.jsonl.profile.json")
  echo "   offline: $offline"
  local fps interval
  fps=$(awk '{print $6}' <<<"$offline")
  interval=$("$py" "$analysis" interval "$bag" "$primary")
  # rosbag play -r: wanted input rate (Hz) x the bag's interval between frames (s).
  local keep_r fast_r
  keep_r=$(awk -v f="$fps" -v i="$interval" 'BEGIN { h = f / 2; if (h > 5) h = 5; printf "%.3g", h * i }')
  fast_r=$(awk -v f="$fps" -v i="$interval" 'BEGIN { printf "%.3g", 4 * f * i }')
  echo "   bag interval $interval s: keeping up -r $keep_r, outpacing -r $fast_r"
  live_run "$name" keeping_up "$bag" "$primary" "$keep_r" "$pipeline" "$@"
  live_run "$name" outpacing "$bag" "$primary" "$fast_r" "$pipeline" "$@"
}

if want doorway; then
  play_topics=("${door_topics[@]}")
  bench_case doorway "$out/door.bag" /points "$root/pipelines/wheelchair_kinect.yaml"
fi
if want rgbd; then
  play_topics=("${rgbd_topics[@]}")
  bench_case rgbd "$out/rgbd.bag" /camera/color/image_raw "$root/pipelines/anymal_rgbd_kalman.yaml" \
    --var labels="$out/rgbd/labels"
fi
if want rgbd_onnx; then
  play_topics=("${rgbd_topics[@]}")
  bench_case rgbd_onnx "$out/rgbd.bag" /camera/color/image_raw \
    "$root/pipelines/anymal_rgbd_kalman_onnx.yaml"
fi

echo "load after: $(cat /proc/loadavg)"
echo
echo "| case, rate | play -r | input Hz at the recorder | frames to the graph | dropped while busy | unpaired | published (node) | Results recorded / played | median ms | p95 ms | max ms |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for row in "${rows[@]}"; do echo "|${row#|}"; done
