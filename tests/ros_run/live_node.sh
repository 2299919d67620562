#!/usr/bin/env bash
# ctest ros_live_node: `lintel ros` as a live node against a real master (docs/ros.md, "Live
# node"). Runs itself again inside `unshare -n` (loopback only: roscpp binds every interface,
# shared/ros1.md), then: roscore; `lintel ros PIPELINE --max-frames N`; `rosbag record` of what it
# publishes; `rostopic echo -n 1` of the markers; `rosbag play` of a simulated bag. The published
# results must equal `lintel run` on the same bag (compare_results.py, 1e-6). Everything started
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
frames=6
pipeline=$root/pipelines/wheelchair_kinect.yaml

"$lintel" sim "$root/sim/scenarios/wheelchair_ajar_door.yaml" --out "$work/scene" \
  --bag "$work/scene.bag" --frames $frames -q >/dev/null
"$lintel" run "$pipeline" --input "$work/scene.bag" -o "$work/offline.jsonl" -q >/dev/null 2>&1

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

timeout 60 "$lintel" ros "$pipeline" --max-frames $frames --threads 2 -q >"$work/node.txt" 2>&1 &
node=$!
pids+=($node)
timeout 60 /usr/lib/rosbag/record -O "$work/published.bag" /lintel/results /lintel/markers \
  >"$work/record.log" 2>&1 &
record=$!
pids+=($record)
timeout 60 rostopic echo -n 1 /lintel/markers >"$work/markers.txt" 2>&1 &
echo_markers=$!
pids+=($echo_markers)
# The node and the recorder subscribe before the bag plays.
for _ in $(seq 100); do
  if rostopic info /points 2>/dev/null | grep -q "/lintel" &&
    rostopic info /lintel/results 2>/dev/null | grep -q "/record"; then break; fi
  sleep 0.2
done
timeout 60 /usr/lib/rosbag/play -q -r 4 "$work/scene.bag" >"$work/play.log" 2>&1 ||
  { echo "FAIL: rosbag play"; cat "$work/play.log"; exit 1; }
wait "$node" || { echo "FAIL: lintel ros exited with $?"; cat "$work/node.txt"; exit 1; }
wait "$echo_markers" || true
sleep 1
kill -INT "$record" 2>/dev/null || true
wait "$record" 2>/dev/null || true
cat "$work/node.txt"

fail() { echo "FAIL: $1"; exit 1; }
grep -q "action: 3" "$work/markers.txt" || fail "the markers subscriber got no DELETEALL"
grep -q 'ns: "doorways"' "$work/markers.txt" || fail "the markers subscriber got no doorway"
/usr/bin/python3 "$root/ros/results_to_jsonl.py" "$work/published.bag" "$work/live.jsonl" >/dev/null ||
  fail "no results were recorded"
echo -n "live results against lintel run on the bag: "
python3 "$here/compare_results.py" "$work/offline.jsonl" "$work/live.jsonl" --min-detections $frames ||
  fail "the live node published other results"
elapsed_ms=$(( ($(date +%s%N) - started) / 1000000 ))
printf "live round trip: %d.%03d s\n" $((elapsed_ms / 1000)) $((elapsed_ms % 1000))
