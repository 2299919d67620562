#!/usr/bin/env bash
# The handle heat-map network from scratch (docs/learn.md, "Handle heat-map network"): render the
# simulated RGB-D set (learn/handle_data.py), train learn/train_handle.py, export to
# models/handle_net.onnx with the OpenCV-vs-PyTorch check and time it. Every step resumes: run
# it again after an interruption (rendered scenes are skipped, training continues from last.pt).
#
#   bash scripts/train_handle_net.sh [DATA [RUN]]     (default /work/data-handles, runs/handle)
#
# Environment: SCENES (train scenes, default 350 as scripts/render_handle_set.sh, 10 frames
# each; the test split gets a quarter as many), EPOCHS (6: the first stage, validated on the test
# split), STAGE2_EPOCHS (4: a second stage from the first stage's weights at a third of the
# learning rate; 0 skips it), BATCH (16),
# THREADS (2), MODEL (small). The test split is validation only (history.csv); the export is
# final.pt (the last EMA weights), not best.pt, which is chosen on that split.
# Budget: docs/learn.md gives the measured images/s: 6 + 4 epochs of 3,500 frames at 448 px take
# about 1 h 40 min on two threads (THREADS=2, the default) of an otherwise idle machine, plus
# 10-30 min of rendering. The shipped model is these two stages (its second stage started
# from the first stage's export through learn/import_handle.py, the first run's checkpoint
# being lost; from final.pt here).
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-/work/data-handles}
run=${2:-runs/handle}
py=/usr/bin/python3
export OMP_WAIT_POLICY=PASSIVE
lintel=build/lintel
[[ -x $lintel ]] || { echo "error: $lintel not found (cmake --build build --target lintel)" >&2; exit 1; }
[[ -f learn/handle_data.py ]] || { echo "error: learn/handle_data.py (the data) is missing" >&2; exit 1; }
scenes=${SCENES:-350}
$py -m learn.handle_data render --out "$data/train" --split train --scenes "$scenes" --seed 1 \
  --lintel "$lintel"
$py -m learn.handle_data render --out "$data/test" --split test --scenes $(( (scenes + 3) / 4 )) \
  --seed 2 --lintel "$lintel"
scene_dirs() { find "$1" -mindepth 1 -maxdepth 1 -type d -name 's[0-9]*' ! -name '*.partial' | sort; }
train_args=() val_args=()
while read -r d; do train_args+=(--data "$d"); done < <(scene_dirs "$data/train")
while read -r d; do val_args+=(--val "$d"); done < <(scene_dirs "$data/test")
$py -m learn.train_handle --out "$run" "${train_args[@]}" "${val_args[@]}" \
  --model "${MODEL:-small}" --size 448 --epochs "${EPOCHS:-6}" --batch "${BATCH:-16}" \
  --threads "${THREADS:-2}" --seed 1
final=$run/final.pt
stage2=${STAGE2_EPOCHS:-4}
if ((stage2 > 0)); then
  # Stage 2: the first stage's weights, a new warm-up + cosine at a third of the learning rate
  # (a warm restart), no validation pass (it costs ~2 min an epoch).
  $py -m learn.train_handle --out "$run/stage2" "${train_args[@]}" --init "$run/final.pt" \
    --model "${MODEL:-small}" --size 448 --epochs "$stage2" --batch "${BATCH:-16}" \
    --lr 1e-3 --warmup 0.3 --threads "${THREADS:-2}" --seed 2
  final=$run/stage2/final.pt
fi
mkdir -p models
$py -m learn.export_handle "$final" models/handle_net.onnx --check "$(scene_dirs "$data/test" | head -1)" \
  --time 20
echo "models/handle_net.onnx: build/lintel run pipelines/handle_cnn_rgbd.yaml --input DATASET" >&2
