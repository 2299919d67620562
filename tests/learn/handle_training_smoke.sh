#!/usr/bin/env bash
# Handle-network smoke test (ctest learn_handle_training_smoke, < 1 min): a 3-frame RGB-D
# `lintel sim` dataset read by learn/handle_data.py, a few iterations of learn/train_handle.py,
# a resume, the ONNX export with its OpenCV-vs-PyTorch check, then pipelines/handle_cnn_rgbd.yaml
# through `lintel run` on the exported model. Asserts each step's product, not the model's
# quality (min_score 0: an untrained network's peak still gives a box and a handle).
#   bash tests/learn/handle_training_smoke.sh LINTEL_BINARY
set -euo pipefail
lintel=${1:?usage: handle_training_smoke.sh LINTEL_BINARY}
cd "$(dirname "$0")/../.."
py=/usr/bin/python3
if ! $py -c "import torch, cv2, onnx" 2>/dev/null; then
  echo "skipping: /usr/bin/python3 lacks torch, cv2 or onnx" >&2
  exit 77
fi
if [ ! -f learn/handle_data.py ]; then
  echo "skipping: learn/handle_data.py (the sample reader) is not in this tree" >&2
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=1
"$lintel" sim sim/scenarios/thesis_diagonal_view.yaml --out "$work/sim" --frames 3 -q >/dev/null
common=(--data "$work/sim" --model tiny --size 128 --batch 2 --threads 1)
$py -m learn.train_handle --out "$work/run" "${common[@]}" --val "$work/sim" --epochs 1 \
  --iterations 2 >"$work/train.log" 2>&1 || { cat "$work/train.log" >&2; exit 1; }
for f in last.pt best.pt final.pt history.csv; do
  [ -s "$work/run/$f" ] || { echo "training wrote no $f" >&2; cat "$work/train.log" >&2; exit 1; }
done
awk -F, 'NR == 2 && $1 == 1 && $8 != "" { ok = 1 } END { exit !ok }' "$work/run/history.csv" ||
  { echo "history.csv has no epoch-1 row with a validation score" >&2; cat "$work/run/history.csv" >&2; exit 1; }
# Resume: a second call continues from last.pt (epoch 2) instead of starting again.
$py -m learn.train_handle --out "$work/run" "${common[@]}" --epochs 2 --iterations 4 \
  >"$work/resume.log" 2>&1 || { cat "$work/resume.log" >&2; exit 1; }
grep -q "resumed from .* after epoch 1" "$work/resume.log" ||
  { echo "no resume" >&2; cat "$work/resume.log" >&2; exit 1; }
rows=$(grep -c "^[0-9]" "$work/run/history.csv")
[ "$rows" -eq 2 ] || { echo "history.csv: expected 2 epochs, got $rows" >&2; exit 1; }
$py -m learn.export_handle "$work/run/final.pt" "$work/handle.onnx" --check "$work/sim" \
  --check-count 2 2>"$work/export.log" || { cat "$work/export.log" >&2; exit 1; }
grep -q "output \[1, 5, 32, 32\]" "$work/export.log" || { cat "$work/export.log" >&2; exit 1; }
grep -q "OpenCV DNN vs PyTorch on 2 inputs" "$work/export.log" || { cat "$work/export.log" >&2; exit 1; }
"$lintel" run pipelines/handle_cnn_rgbd.yaml --input "$work/sim" --output "$work/r.jsonl" -q \
  --var model="$work/handle.onnx" --var min_score=0 --set "handle_net.input_size=[128,128]"
lines=$(wc -l <"$work/r.jsonl")
[ "$lines" -eq 3 ] || { echo "expected 3 results lines, got $lines" >&2; exit 1; }
$py - "$work/r.jsonl" <<'PY'
import json, math, sys
found = 0
for n, line in enumerate(open(sys.argv[1]), 1):
    r = json.loads(line)
    boxes, handles = r.get("boxes"), r.get("handles")
    assert boxes and boxes[0]["class"] == "handle", f"line {n}: no handle box: {line[:300]}"
    for h in handles:  # none when the peak has no depth (an untrained map's peak may be sky)
        assert all(math.isfinite(v) for v in h["position"]), f"line {n}: {h}"
        q = h["orientation"]
        assert abs(math.sqrt(sum(v * v for v in q)) - 1) < 1e-3, f"line {n}: quaternion {q}"
        found += 1
assert found, "no frame gave a 3D handle"
PY
echo "handle training smoke: trained, resumed, exported, checked and run through lintel" >&2
