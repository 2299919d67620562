#!/usr/bin/env bash
# Records the shipped detector's boxes on three DoorDetect dev photos into
# tests/detect/shipped_detector_expected.json (the regression test ShippedDetector.*). Run after
# retraining models/doors_lintel.onnx, and say so in the commit.
#   bash tests/detect/record_shipped_detector.sh PHOTO PHOTO PHOTO
set -euo pipefail
cd "$(dirname "$0")/../.."
(($# == 3)) || { echo "usage: record_shipped_detector.sh PHOTO PHOTO PHOTO (dev file names)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/photos"
for name in "$@"; do cp "../shared/data/doordetect-dev/images/$name" "$work/photos/"; done
build/lintel run pipelines/image_doors_learned.yaml --threads 1 --input "$work/photos" \
  --output "$work/r.jsonl" -q
/usr/bin/python3 - "$work/r.jsonl" >tests/detect/shipped_detector_expected.json <<'PY'
import json, re, sys
# The per-class thresholds of the pipeline's vars (door, handle, cabinet door, refrigerator door).
text = open("pipelines/image_doors_learned.yaml").read()
values = re.search(r"^  class_score_thresholds: \[([^\]]*)\]", text, re.M).group(1)
names = ["door", "handle", "cabinet door", "refrigerator door"]
thresholds = dict(zip(names, (float(v) for v in values.split(","))))
photos = {}
for line in open(sys.argv[1]):
    r = json.loads(line)
    photos[r["source"]] = [{"class": b["class"], "xyxy": [round(v, 2) for v in b["xyxy"]],
                            "score": round(b["score"], 4)} for b in r["boxes"]]
print(json.dumps({"model": "models/doors_lintel.onnx", "pipeline": "pipelines/image_doors_learned.yaml",
                  "class_thresholds": thresholds, "photos": photos}, indent=1))
PY
echo "wrote tests/detect/shipped_detector_expected.json" >&2
