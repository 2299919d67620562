#!/usr/bin/env bash
# Reproduces the shipped door / handle detector (models/doors_lintel.onnx, docs/learn.md) from
# scratch on this machine's CPU: trains on ../shared/data/doordetect-train (with
# LINTEL_USE_SYNTH=1 also on the synthetic photo set, rendered first; the shipped recipe does not:
# docs/learn.md, "What the synthetic set buys"), selects the
# checkpoint on doordetect-dev, exports it to ONNX, checks OpenCV DNN against PyTorch and scores
# it with `lintel run` + `lintel eval`. Resumable: run it again after an interruption and every
# finished step is kept (the synthetic set, the training's last.pt).
#   bash scripts/train_detector.sh                 # runs/detector/, then models/doors_lintel.onnx
#   LINTEL_TRAIN_THREADS=2 LINTEL_RUN=runs/detector bash scripts/train_detector.sh
set -euo pipefail
cd "$(dirname "$0")/.."
run=${LINTEL_RUN:-runs/detector}
threads=${LINTEL_TRAIN_THREADS:-2}
synth=${LINTEL_SYNTH:-runs/synth}
# The recipe of the shipped model (docs/learn.md, "Recipe"): trained at 384 px, exported at 448.
recipe_args=(--model small --size 384 --epochs 40 --batch 32 --seed 1)
use_synth=${LINTEL_USE_SYNTH:-0}
size=448

bash scripts/install_packages.sh python3-torch python3-torchvision python3-opencv python3-onnx
export OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=$threads
started=$(date +%s)
bash scripts/setup.sh lintel  # the lintel program renders the synthetic set and scores the model
synth_args=()
if [ "$use_synth" = 1 ]; then
  if [ ! -d "$synth" ]; then
    echo "train_detector: rendering the synthetic set into $synth" >&2
    /usr/bin/python3 learn/synth.py --out "$synth" --count 4000 --seed 1 --jobs 2 \
      --lintel build/lintel
  fi
  synth_args=(--synth "$synth")
fi
echo "train_detector: training into $run (resumes from $run/last.pt)" >&2
/usr/bin/python3 -m learn.train --out "$run" --train ../shared/data/doordetect-train \
  --dev ../shared/data/doordetect-dev --threads "$threads" "${recipe_args[@]}" "${synth_args[@]}"
mkdir -p models
/usr/bin/python3 -m learn.export "$run/best.pt" models/doors_lintel.onnx --size "$size" \
  --check ../shared/data/doordetect-dev
build/lintel run pipelines/image_doors_learned.yaml --input ../shared/data/doordetect-dev/images \
  --output "$run/dev.jsonl" -q
build/lintel eval --gt ../shared/data/doordetect-dev --pred "$run/dev.jsonl" --metrics boxes
echo "train_detector: done in $(($(date +%s) - started)) s" >&2
