#!/usr/bin/env bash
# ctest ros_live_node: `lintel ros` as a live node against a real master (docs/ros.md, "Live
# node"). Runs itself again inside `unshare -n` (loopback only: roscpp binds every interface,
# shared/ros1.md), then: roscore; for a depth-cloud (doorway) and an RGB-D (Kalman tracker)
# pipeline, `lintel ros PIPELINE --max-frames N`, `rosbag record` of what it publishes,
# `rostopic echo -n 1` of the markers, `rosbag play` of a simulated bag. The published results
# must equal `lintel run` on the same bag (compare_results.py, 1e-6). Everything started
# is stopped by its PID; every step is bounded by `timeout`. Prints the run time.
#   live_node.sh LINTEL
set -euo pipefail
if [[ ${LINTEL_IN_NETNS:-} != 1 ]]; then
  exec env LINTEL_IN_NETNS=1 unshare -n "$0" "$@"
fi
ip link set lo up
started=$(date +%s%N)
lintel=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  sleep 0.5
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
export ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1
export ROS_HOME=$work/ros ROS_LOG_DIR=$work/log
pipeline=$root/pipelines/wheelchair_kinect.yaml
"$lintel" sim "$root/sim/scenarios/wheelchair_ajar_door.yaml" --out "$work/scene" \
  --bag "$work/scene.bag" --frames 6 -q >/dev/null
"$lintel" sim "$root/sim/scenarios/thesis_diagonal_view.yaml" --out "$work/rgbd" \
  --bag "$work/rgbd.bag" --frames 10 -q >/dev/null

# Without a master the node says so and exits instead of blocking.
status=0
timeout 20 "$lintel" ros "$pipeline" --master-timeout 1 >"$work/no_master.txt" 2>&1 || status=$?
if [[ $status == 0 ]] || ! grep -q "no ROS master at http://127.0.0.1:11311" "$work/no_master.txt"; then
  echo "FAIL: without a master (exit $status):"; cat "$work/no_master.txt"; exit 1
fi

roscore -p 11311 >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  rostopic list >/dev/null 2>&1 && break
  sleep 0.2
done
rostopic list >/dev/null 2>&1 || { echo "FAIL: roscore did not come up"; cat "$work/roscore.log"; exit 1; }

fail() { echo "FAIL: $1"; exit 1; }

# name bag primary-topic frames play-rate pipeline [pipeline args...]
live_case() {
  local name=$1 bag=$2 primary=$3 frames=$4 rate=$5 case_pipeline=$6
  shift 6
  "$lintel" run "$case_pipeline" --input "$bag" -o "$work/$name.offline.jsonl" -q "$@" \
    >/dev/null 2>&1
  timeout 60 "$lintel" ros "$case_pipeline" --max-frames "$frames" --threads 2 -q "$@" \
    >"$work/$name.node.txt" 2>&1 &
  local node=$!
  pids+=($node)
  # -l N: the recorder stops by itself once it has N messages on each topic.
  timeout 90 /usr/lib/rosbag/record -l "$frames" -O "$work/$name.published.bag" /lintel/results \
    /lintel/markers >"$work/$name.record.log" 2>&1 &
  local record=$!
  pids+=($record)
  timeout 60 rostopic echo -n 1 /lintel/markers >"$work/$name.markers.txt" 2>&1 &
  local echo_markers=$!
  pids+=($echo_markers)
  # The node and the recorder subscribe before the bag plays.
  for _ in $(seq 100); do
    if rostopic info "$primary" 2>/dev/null | grep -q "/lintel" &&
      rostopic info /lintel/results 2>/dev/null | grep -q "/record"; then break; fi
    sleep 0.2
  done
  # -d 2: the player waits after advertising, so that its connections to the node's
  # subscribers (all of them: colour, depth, camera_info, tf, odometry) are up before the first
  # message (shared/ros1.md).
  timeout 60 /usr/lib/rosbag/play -q -d 2 -r "$rate" "$bag" >"$work/$name.play.log" 2>&1 ||
    { echo "FAIL: rosbag play"; cat "$work/$name.play.log"; exit 1; }
  # The node stops by itself after --max-frames; if frames were lost it never gets there: stop
  # it 10 s after the playback, and the comparison below says what is missing.
  for _ in $(seq 100); do
    kill -0 "$node" 2>/dev/null || break
    sleep 0.1
  done
  kill -INT "$node" 2>/dev/null && echo "$name: lintel ros had not stopped 10 s after the playback"
  local status=0
  wait "$node" || status=$?
  if [[ $status != 0 ]]; then
    echo "FAIL: lintel ros exited with $status"; cat "$work/$name.node.txt"; exit 1
  fi
  wait "$echo_markers" || true
  # A loaded machine delivers the last messages late: wait up to 20 s for the recorder to have
  # them all; if it never does, a message was lost, and the comparison says which.
  for _ in $(seq 200); do
    kill -0 "$record" 2>/dev/null || break
    sleep 0.1
  done
  kill -INT "$record" 2>/dev/null && echo "$name: the recorder did not get $frames Results"
  wait "$record" 2>/dev/null || true
  grep -v "warning: output" "$work/$name.node.txt"
  grep -q "action: 3" "$work/$name.markers.txt" || fail "$name: the markers subscriber got no DELETEALL"
  /usr/bin/python3 "$root/ros/results_to_jsonl.py" "$work/$name.published.bag" \
    "$work/$name.live.jsonl" >/dev/null || fail "$name: no results were recorded"
  echo -n "$name: live results against lintel run on the bag: "
  python3 "$here/compare_results.py" "$work/$name.offline.jsonl" "$work/$name.live.jsonl" \
    --min-detections "$frames" --ignore track,attributes,cloud ||
    fail "$name: the live node published other results"
}

# Depth clouds (PointCloud2, 1 s apart, played at 4 Hz): open doorways.
live_case doorway "$work/scene.bag" /points 6 4 "$pipeline"
grep -q 'ns: "doorways"' "$work/doorway.markers.txt" || fail "the markers subscriber got no doorway"
# Colour + depth + CameraInfo (0.1 s apart, played at 5 Hz): the door tracked by the Kalman filter,
# its boxes from the simulator's labels (matched by frame number, so no frame may be lost).
live_case rgbd "$work/rgbd.bag" /camera/color/image_raw 10 0.5 \
  "$root/pipelines/anymal_rgbd_kalman.yaml" --var "labels=$work/rgbd/labels"
grep -q 'ns: "doors"' "$work/rgbd.markers.txt" || fail "the markers subscriber got no door"
elapsed_ms=$(( ($(date +%s%N) - started) / 1000000 ))
printf "live round trip: %d.%03d s\n" $((elapsed_ms / 1000)) $((elapsed_ms % 1000))
