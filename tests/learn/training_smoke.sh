#!/usr/bin/env bash
# Training smoke test (ctest learn_training_smoke, < 1 min): a few iterations of learn/train.py on
# a handful of DoorDetect photos, export to ONNX with the OpenCV check, then `lintel run` with
# detect.onnx on the exported model. Asserts each step's product, not the model's quality.
#   bash tests/learn/training_smoke.sh LINTEL_BINARY
set -euo pipefail
lintel=${1:?usage: training_smoke.sh LINTEL_BINARY}
cd "$(dirname "$0")/../.."
data=../shared/data/doordetect-train
if [ ! -d "$data/images" ]; then
  echo "skipping: no $data" >&2
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMP_WAIT_POLICY=PASSIVE OMP_NUM_THREADS=1
/usr/bin/python3 -m learn.train --out "$work/run" --train "$data" --dev ../shared/data/doordetect-dev \
  --limit 8 --iterations 3 --batch 4 --size 128 --model tiny --threads 1 >"$work/train.log" 2>&1 ||
  { cat "$work/train.log" >&2; exit 1; }
for f in last.pt best.pt final.pt history.csv; do
  [ -s "$work/run/$f" ] || { echo "training wrote no $f" >&2; cat "$work/train.log" >&2; exit 1; }
done
grep -q "dev_map50" "$work/run/history.csv" || { echo "history.csv has no dev score" >&2; exit 1; }
# Resume: a second call continues from last.pt instead of starting again.
/usr/bin/python3 -m learn.train --out "$work/run" --train "$data" --limit 8 --iterations 3 \
  --batch 4 --size 128 --model tiny --threads 1 --epochs 2 >"$work/resume.log" 2>&1 ||
  { cat "$work/resume.log" >&2; exit 1; }
grep -q "resumed from" "$work/resume.log" || { echo "no resume" >&2; cat "$work/resume.log" >&2; exit 1; }
/usr/bin/python3 -m learn.export "$work/run/final.pt" "$work/model.onnx" --size 128 \
  --check "$data" --check-count 2 2>"$work/export.log" ||
  { cat "$work/export.log" >&2; exit 1; }
mkdir -p "$work/photos"
photos=("$data"/images/*)
cp "${photos[@]:0:3}" "$work/photos/"
cat >"$work/p.yaml" <<YAML
version: 1
name: smoke
source: {id: input, type: io.image_source}
nodes:
  - id: detect
    type: detect.onnx
    params: {model: $work/model.onnx, input_size: [128, 128],
             classes: "door,handle,cabinet door,refrigerator door", score_threshold: 0.001}
    inputs: {image: input.image}
outputs: {boxes: detect.boxes}
YAML
"$lintel" run "$work/p.yaml" --input "$work/photos" --output "$work/r.jsonl" -q
lines=$(wc -l <"$work/r.jsonl")
[ "$lines" -eq 3 ] || { echo "expected 3 results lines, got $lines" >&2; exit 1; }
grep -q '"boxes":\[{' "$work/r.jsonl" || { echo "no box at score >= 0.001" >&2; head -c 600 "$work/r.jsonl" >&2; exit 1; }
echo "training smoke: trained, resumed, exported, checked and run through lintel" >&2
