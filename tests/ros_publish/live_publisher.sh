#!/usr/bin/env bash
# ctest ros_publish.live_publisher: ros.publisher on a real master. Runs itself again inside
# `unshare -n` (loopback only: roscpp binds every interface, shared/ros1.md), starts roscore,
# subscribes with `rostopic echo -n 1` to both topics, runs the publisher, and checks what the
# subscribers printed. Everything started is stopped by its PID.
#   live_publisher.sh PUBLISHER PYTHONPATH
set -euo pipefail
if [[ ${LINTEL_IN_NETNS:-} != 1 ]]; then
  exec env LINTEL_IN_NETNS=1 unshare -n "$0" "$@"
fi
ip link set lo up
publisher=$1
export PYTHONPATH=$2${PYTHONPATH:+:$PYTHONPATH}
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
export ROS_MASTER_URI=http://127.0.0.1:11311 ROS_IP=127.0.0.1
export ROS_HOME=$work/ros ROS_LOG_DIR=$work/log

# No master yet: the node must say so instead of blocking (exit 3).
status=0
timeout 20 "$publisher" 1 >"$work/no_master.txt" 2>&1 || status=$?
if [[ $status != 3 ]] || ! grep -q "no ROS master at http://127.0.0.1:11311" "$work/no_master.txt"; then
  echo "FAIL: without a master (exit $status):"; cat "$work/no_master.txt"; exit 1
fi

roscore -p 11311 >"$work/roscore.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  rostopic list >/dev/null 2>&1 && break
  sleep 0.2
done
rostopic list >/dev/null 2>&1 || { echo "FAIL: roscore did not come up"; cat "$work/roscore.log"; exit 1; }

timeout 30 rostopic echo -n 1 /lintel/results >"$work/results.txt" 2>&1 &
pids+=($!)
echo_results=$!
timeout 30 rostopic echo -n 1 /lintel/markers >"$work/markers.txt" 2>&1 &
pids+=($!)
echo_markers=$!

timeout 60 "$publisher" 6 >"$work/publisher.txt" 2>&1 || { echo "FAIL: publisher"; cat "$work/publisher.txt"; exit 1; }
wait "$echo_results" || true
wait "$echo_markers" || true
cat "$work/publisher.txt"
fail() { echo "FAIL: $1"; echo "--- results:"; cat "$work/results.txt"; echo "--- markers:"; head -30 "$work/markers.txt"; exit 1; }
grep -q "ROS is not initialised" "$work/publisher.txt" || fail "no clear error before ros::init"
grep -q 'state: "ajar"' "$work/results.txt" || fail "the subscriber got no ajar door"
grep -q 'frame_id: "map"' "$work/results.txt" || fail "Results not in the world frame map"
grep -q 'frame_id: "world"' "$work/results.txt" || fail "Results frame_id is not world"
grep -Eq 'secs: 1[0-9][0-9]$' "$work/results.txt" || fail "stamp is not the frame's t"
grep -q 'action: 3' "$work/markers.txt" || fail "no DELETEALL marker"
grep -q 'text: "ajar 23' "$work/markers.txt" || fail "no ajar 23 label"
echo "ok: a live subscriber received Results and MarkerArray"
