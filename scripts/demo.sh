#!/usr/bin/env bash
# Sets up lintel and runs the main job on the bundled defaults, scoring each run against the
# simulator's ground truth:
#  1. the default scenario (a corridor with an open doorway and a closed door with a lever
#     handle, seen by a Kinect-class depth camera on an approaching robot) through the
#     wheelchair open-doorway pipeline (Derry & Argall): the paper's Table I for 20 frames;
#  2. a closed door with a lever handle scanned by a PR2-style tilting laser from four
#     viewpoints through the door and handle pipeline (Rusu et al.): door found and handle
#     within the caging-grasp tolerance;
#  3. a stereo pair approaching a closed lever door from 2 m through the DRC Atlas stereo
#     pipeline: doors and handles in 3D and their boxes in the left image, with overlay
#     pictures of what was found in results/stereo_close_range_overlays/.
# Everything is written under results/ (datasets, results JSON Lines, reports with plots).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p results

run_case() {  # scenario pipeline name metrics [lintel run options...]
  local scenario=$1 pipeline=$2 name=$3 metrics=$4
  shift 4
  echo "== $name: $scenario through $pipeline"
  rm -rf "results/$name"
  ./build/lintel sim "$scenario" --out "results/$name" --seed 1
  ./build/lintel run "$pipeline" --input "results/$name" --output "results/$name.jsonl" --profile "$@"
  echo "-- first results line with a detection (else the first line):"
  { grep -m1 -E '"(doors|doorways)":\[\{' "results/$name.jsonl" || head -n 1 "results/$name.jsonl"; } |
    cut -c1-400
  ./build/lintel eval --gt "results/$name" --pred "results/$name.jsonl" --metrics "$metrics" \
    --report "results/${name}_report"
}

run_case sim/scenarios/default.yaml pipelines/wheelchair_kinect.yaml default_scene doorways
run_case sim/scenarios/laser_closed_door.yaml pipelines/pr2_tilting_laser.yaml laser_closed_door doors
rm -rf results/stereo_close_range_overlays
run_case sim/scenarios/stereo_close_range.yaml pipelines/atlas_stereo.yaml stereo_close_range doors,boxes \
  --var overlay_dir=results/stereo_close_range_overlays
