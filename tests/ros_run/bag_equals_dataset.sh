#!/usr/bin/env bash
# A simulated dataset and the same dataset written as a ROS 1 bag (`lintel sim --bag`) give the
# same results through `lintel run`, for each pipeline family: the same frame count and the same
# doors, doorways, handles and boxes to 1e-6 (docs/ros.md, "Bags as input"). So does the bag
# converted back into a dataset folder (`lintel convert bag`).
#   bash tests/ros_run/bag_equals_dataset.sh LINTEL
set -euo pipefail
lintel=$1
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# scenario frames pipeline min-detections [extra run args...]
check() {
  local scenario=$1 frames=$2 pipeline=$3 minimum=$4
  shift 4
  local name
  name=$(basename "$scenario" .yaml)
  "$lintel" sim "$root/sim/scenarios/$scenario" --out "$work/$name" --bag "$work/$name.bag" \
    --frames "$frames" -q >/dev/null
  "$lintel" run "$root/pipelines/$pipeline" --input "$work/$name" -o "$work/$name.dataset.jsonl" \
    -q "$@" >/dev/null 2>&1
  "$lintel" run "$root/pipelines/$pipeline" --input "$work/$name.bag" -o "$work/$name.bag.jsonl" \
    -q "$@" >/dev/null 2>"$work/$name.bag.log" || { cat "$work/$name.bag.log"; return 1; }
  echo -n "$pipeline on $name.bag: "
  python3 "$here/compare_results.py" "$work/$name.dataset.jsonl" "$work/$name.bag.jsonl" \
    --min-detections "$minimum"
  rm -rf "$work/$name.converted"
  "$lintel" convert bag "$work/$name.bag" --out "$work/$name.converted" >/dev/null
  "$lintel" run "$root/pipelines/$pipeline" --input "$work/$name.converted" \
    -o "$work/$name.converted.jsonl" -q "$@" >/dev/null 2>&1
  echo -n "$pipeline on $name.bag converted to a dataset: "
  python3 "$here/compare_results.py" "$work/$name.dataset.jsonl" "$work/$name.converted.jsonl" \
    --min-detections "$minimum"
}

check wheelchair_ajar_door.yaml 6 wheelchair_kinect.yaml 6            # PointCloud2 XYZ
check laser_closed_door.yaml 3 pr2_tilting_laser.yaml 3              # PointCloud2 XYZI
check thesis_diagonal_view.yaml 10 anymal_rgbd_kalman.yaml 10 \
  --var "labels=$work/thesis_diagonal_view/labels"                    # Image + depth + CameraInfo
check thesis_diagonal_view.yaml 10 image_doors.yaml 10               # Image + CameraInfo
check stereo_close_range.yaml 8 atlas_stereo.yaml 4                    # rectified stereo pair
