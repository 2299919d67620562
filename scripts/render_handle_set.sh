#!/usr/bin/env bash
# Renders the handle heat-map data set (docs/learn.md, "Handle heat-map data"): OUT/train and
# OUT/test, each a folder of lintel datasets, then prints their counts and distances.
# Resumable: run it again after an interruption and finished scenes are skipped.
#
#   bash scripts/render_handle_set.sh OUT [--scenes N] [--test-scenes M] [--lintel PATH]
#
# N train scenes (default 350, ~3500 frames, ~15-20 min on 2 cores), M test scenes
# (default N / 4), 10 viewpoints per scene; seeds 1 (train) and 2 (test).
set -euo pipefail
usage() { echo "usage: $0 OUT [--scenes N] [--test-scenes M] [--lintel PATH]" >&2; exit 2; }
[[ $# -ge 1 ]] || usage
out=$1
shift
scenes=350
test_scenes=
lintel=build/lintel
while [[ $# -gt 0 ]]; do
  case $1 in
    --scenes) scenes=$2; shift 2 ;;
    --test-scenes) test_scenes=$2; shift 2 ;;
    --lintel) lintel=$2; shift 2 ;;
    *) usage ;;
  esac
done
test_scenes=${test_scenes:-$(( (scenes + 3) / 4 ))}
cd "$(dirname "$0")/.."
[[ -x $lintel ]] || { echo "error: $lintel not found (build the lintel target)" >&2; exit 1; }
py=/usr/bin/python3
for split in train test; do
  n=$scenes seed=1
  [[ $split == test ]] && n=$test_scenes seed=2
  start=$(date +%s)
  $py -m learn.handle_data render --out "$out/$split" --split $split --scenes "$n" \
      --seed $seed --jobs 2 --lintel "$lintel"
  echo "$split: render time $(( $(date +%s) - start )) s" >&2
done
$py -m learn.handle_data stats "$out/train" "$out/test"
