#!/usr/bin/env bash
# Sets up lintel and runs the main job on the bundled example dataset.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
mkdir -p results
./build/lintel run pipelines/cloud_preprocess.yaml --input examples/doorway_scan \
  --output results/doorway_scan.jsonl --profile
