#!/usr/bin/env bash
# Records the shipped handle network's handles on the two bundled simulated RGB-D scenes
# (tests/detect/handle_scenes/, two scenes of learn/handle_data.py's held-out test split, 10
# frames each) into tests/detect/shipped_handle_net_expected.json, what the regression test
# ShippedHandleNet.* compares with. Run after retraining models/handle_net.onnx, and say so in
# the commit.
#   bash tests/detect/record_shipped_handle_net.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for scene in tests/detect/handle_scenes/*.yaml; do
  name=$(basename "$scene" .yaml)
  build/lintel sim "$scene" --out "$work/$name" --seed 1 -q >/dev/null
  build/lintel run pipelines/handle_cnn_rgbd.yaml --threads 1 --input "$work/$name" \
    --output "$work/$name.jsonl" -q >/dev/null
done
/usr/bin/python3 - "$work" >tests/detect/shipped_handle_net_expected.json <<'PY'
import json, pathlib, sys
scenes = {}
for results in sorted(pathlib.Path(sys.argv[1]).glob("*.jsonl")):
    frames = []
    for line in open(results):
        r = json.loads(line)
        frames.append({"frame": r["frame"],
                       "handles": [{"position": [round(v, 4) for v in h["position"]],
                                    "axis": [round(v, 4) for v in h["axis"]],
                                    "score": round(h["score"], 4)} for h in r["handles"]]})
    scenes[results.stem] = frames
print(json.dumps({"model": "models/handle_net.onnx", "pipeline": "pipelines/handle_cnn_rgbd.yaml",
                  "sim_seed": 1, "scenes": scenes}, indent=1))
PY
echo "wrote tests/detect/shipped_handle_net_expected.json" >&2
