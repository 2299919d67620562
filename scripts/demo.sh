#!/usr/bin/env bash
# Sets up lintel and runs the main job on the bundled default: simulate the default
# scenario (a corridor with an open doorway and a closed door, seen by a depth camera on an
# approaching robot), run a pipeline over it, and score the results against the simulator's
# ground truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p results
rm -rf results/default_scene
./build/lintel sim sim/scenarios/default.yaml --out results/default_scene --seed 1
./build/lintel run pipelines/cloud_preprocess.yaml --input results/default_scene \
  --output results/default_scene.jsonl --profile
./build/lintel eval --gt results/default_scene --pred results/default_scene.jsonl \
  --report results/default_scene_report
