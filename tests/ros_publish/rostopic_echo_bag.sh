#!/usr/bin/env bash
# ctest ros_publish.rostopic_echo_reads_a_results_bag: a bag written by ResultsBagWriter, read
# back by ROS's own `rostopic echo -b` through the generated lintel_msgs Python module (no
# master: -b reads the bag file).
#   rostopic_echo_bag.sh WRITER PYTHONPATH
set -euo pipefail
writer=$1
export PYTHONPATH=$2${PYTHONPATH:+:$PYTHONPATH}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export ROS_HOME=$work/ros ROS_LOG_DIR=$work/log

"$writer" "$work/results.bag"
results=$(timeout 30 rostopic echo -b "$work/results.bag" -n 1 /lintel/results)
markers=$(timeout 30 rostopic echo -b "$work/results.bag" -n 1 /lintel/markers)
fail() { echo "FAIL: $1"; echo "--- results:"; echo "$results"; echo "--- markers:"; echo "$markers" | head -40; exit 1; }
grep -q 'state: "ajar"' <<<"$results" || fail "no ajar door in the Results"
grep -q 'frame_id: "base_link"' <<<"$results" || fail "Results not in base_link"
grep -q 'has_handle: True' <<<"$results" || fail "the door's handle is missing"
grep -q 'action: 3' <<<"$markers" || fail "no DELETEALL marker"
grep -q 'ns: "door_labels"' <<<"$markers" || fail "no door label marker"
grep -q 'text: "ajar 23' <<<"$markers" || fail "the label does not say ajar 23"
# Two frames on each topic.
count=$(timeout 30 rostopic echo -b "$work/results.bag" -p /lintel/results | tail -n +2 | wc -l)
[[ $count == 2 ]] || fail "expected 2 Results, got $count"
echo "ok: rostopic echo decoded the Results and the MarkerArray"
