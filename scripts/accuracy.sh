#!/usr/bin/env bash
# Regenerates docs/accuracy.md: for each suite (a pipeline and the simulator scenarios that
# replicate its paper's experiments), simulate every scenario, run the pipeline on it, and
# score all runs as one set of the paper's tables with `lintel eval`.
#   bash scripts/accuracy.sh [SUITE...]     suites: laser doorway stereo image_sim image_sim_learned
#                                           image_doors image_learned image_learned_curve kalman closerange
#                                           handles_cnn handles_boxes (default: all)
# Work files go to results/accuracy/SUITE/ (datasets, results) and results/accuracy/report_SUITE/. Needs a built tree
# (bash scripts/setup.sh; LINTEL_BIN picks another binary). Seeds are fixed, so the figures
# are reproducible.
set -euo pipefail
cd "$(dirname "$0")/.."
LINTEL=${LINTEL_BIN:-./build/lintel}
WORK=results/accuracy
SEED=${LINTEL_ACCURACY_SEED:-1}

# suite name | pipeline (and lintel run options) | scenario glob | eval sections | title
SUITES=(
  "laser|pipelines/pr2_tilting_laser.yaml|sim/scenarios/laser_*.yaml|doors|Laser door and handle identification (Rusu et al., section VI)"
  "doorway|pipelines/wheelchair_kinect.yaml|sim/scenarios/wheelchair_*.yaml|doorways|Open-doorway detection (Derry & Argall, Table I)"
  "stereo|pipelines/atlas_stereo.yaml|sim/scenarios/stereo_*.yaml|doors|Stereo door and handle detection (DRC Atlas poster, sections B-D)"
  "image_sim|pipelines/image_doors.yaml --set input.sensor=left|sim/scenarios/stereo_far_range.yaml|boxes|2D door and handle boxes on a simulated sequence (image_doors on stereo_far_range's left images)"
  "image_sim_learned|pipelines/image_doors_learned.yaml --set input.sensor=left|sim/scenarios/stereo_far_range.yaml|boxes|2D door and handle boxes on a simulated sequence (the learned detector on stereo_far_range's left images)"
)

wanted=("$@")
selected() {
  [[ ${#wanted[@]} -eq 0 ]] && return 0
  local w
  for w in "${wanted[@]}"; do [[ "$w" == "$1" ]] && return 0; done
  return 1
}

mkdir -p "$WORK"
sections=()
for entry in "${SUITES[@]}"; do
  IFS='|' read -r suite pipeline glob metrics title <<<"$entry"
  selected "$suite" || continue
  eval_args=()
  dir="$WORK/$suite"
  mkdir -p "$dir"
  for scenario in $glob; do
    name=$(basename "$scenario" .yaml)
    echo "accuracy: $suite: $name" >&2
    "$LINTEL" sim "$scenario" --out "$dir/$name" --seed "$SEED" --quiet >/dev/null
    # shellcheck disable=SC2086  # the pipeline field holds the pipeline and its options
    "$LINTEL" run $pipeline --input "$dir/$name" --output "$dir/$name.jsonl" --quiet
    eval_args+=(--gt "$dir/$name" --pred "$dir/$name.jsonl")
  done
  "$LINTEL" eval "${eval_args[@]}" --metrics "$metrics" --report "$WORK/report_$suite" >"$WORK/$suite.md"
  sections+=("$suite|$pipeline|$title")
done

# Suites on real recordings (nothing simulated; skipped when the data is not there):
# suite name | pipeline | input folder | ground truth folder | eval sections | title
REAL_SUITES=(
  "image_doors|pipelines/image_doors.yaml|../shared/data/doordetect-dev/images|../shared/data/doordetect-dev|boxes|2D door boxes on real photos (DoorDetect dev)"
  "image_learned|pipelines/image_doors_learned.yaml|../shared/data/doordetect-dev/images|../shared/data/doordetect-dev|boxes|Door, handle, cabinet and refrigerator door boxes on real photos (DoorDetect dev), the learned detector with its defaults"
  "image_learned_curve|pipelines/image_doors_learned.yaml --set detect.score_threshold=0.001 --set detect.class_score_thresholds=[]|../shared/data/doordetect-dev/images|../shared/data/doordetect-dev|boxes|The learned detector's full ranking on DoorDetect dev (every box scoring >= 0.001: AP and mAP@0.5; its P / R / F1 columns are at that threshold)"
)
for entry in "${REAL_SUITES[@]}"; do
  IFS='|' read -r suite pipeline input gt metrics title <<<"$entry"
  selected "$suite" || continue
  if [[ ! -d "$input" ]]; then
    echo "accuracy: $suite: $input not found, skipped" >&2
    continue
  fi
  echo "accuracy: $suite: $input" >&2
  mkdir -p "$WORK/$suite"
  # shellcheck disable=SC2086  # the pipeline field holds the pipeline and its options
  "$LINTEL" run $pipeline --input "$input" --output "$WORK/$suite/results.jsonl" --quiet
  "$LINTEL" eval --gt "$gt" --pred "$WORK/$suite/results.jsonl" --metrics "$metrics" --report "$WORK/report_$suite" >"$WORK/$suite.md"
  sections+=("$suite|$pipeline|$title")
done

# The RGB-D Kalman tracker (docs/fusion.md): the five thesis scenarios x the four strategies of
# thesis 3.7.2 (Fig. 3.24), the simulator's labels as the detector, scored per strategy with the
# tracking metric against the target door.
if selected kalman; then
  : >"$WORK/kalman.md"
  for strategy in conservative bold aggressive dummy; do
    eval_args=()
    for scenario in sim/scenarios/thesis_*.yaml; do
      name=$(basename "$scenario" .yaml)
      dir="$WORK/kalman/$name"
      [[ -d "$dir" ]] || "$LINTEL" sim "$scenario" --out "$dir" --seed "$SEED" --quiet >/dev/null
      echo "accuracy: kalman: $name $strategy" >&2
      "$LINTEL" run pipelines/anymal_rgbd_kalman.yaml --input "$dir" --output "$dir.$strategy.jsonl" \
        --set tracker.strategy="$strategy" --quiet
      eval_args+=(--gt "$dir" --pred "$dir.$strategy.jsonl")
    done
    { echo "## Strategy $strategy"; echo
      "$LINTEL" eval "${eval_args[@]}" --metrics tracking --target door_target \
        --report "$WORK/report_kalman_$strategy" | sed 's/^## /### /'; echo; } >>"$WORK/kalman.md"
  done
  sections+=("kalman|pipelines/anymal_rgbd_kalman.yaml --set tracker.strategy=S, S = conservative, bold, aggressive, dummy|RGB-D Kalman door tracking (Kalman thesis 3.5, 3.7.2: the five scenarios, four strategies)")
fi

# Close range (docs/fusion.md, "Close range"): the hand-held phone-LiDAR scenarios, the RGB-D
# pipeline with its defaults (nothing set), scored with the tracking metric.
if selected closerange; then
  eval_args=()
  for scenario in sim/scenarios/handheld_*.yaml; do
    name=$(basename "$scenario" .yaml)
    dir="$WORK/closerange/$name"
    mkdir -p "$WORK/closerange"
    echo "accuracy: closerange: $name" >&2
    "$LINTEL" sim "$scenario" --out "$dir" --seed "$SEED" --quiet >/dev/null
    "$LINTEL" run pipelines/anymal_rgbd_kalman.yaml --input "$dir" --output "$dir.jsonl" --quiet
    eval_args+=(--gt "$dir" --pred "$dir.jsonl")
  done
  "$LINTEL" eval "${eval_args[@]}" --metrics tracking --target door_target \
    --report "$WORK/report_closerange" >"$WORK/closerange.md"
  sections+=("closerange|pipelines/anymal_rgbd_kalman.yaml, defaults|Close-range hand-held RGB-D tracking (phone LiDAR; the door never whole in view)")
fi

# Handles in view (issue 18, docs/learn.md "Handle heat-map network"): the held-out simulated
# RGB-D test split of learn/handle_data.py (seed 2: other handle shapes and colours than the
# training split; rendered once, resumable), the handle network with its defaults and the
# box-based geometric handle step with perfect 2D boxes (the simulator's labels), each scored
# with `lintel eval --metrics handles` over all 88 scenes.
HANDLE_TEST=${LINTEL_HANDLE_TEST:-$WORK/handles/test}
for entry in \
  "handles_cnn|pipelines/handle_cnn_rgbd.yaml|Handles in view: the handle heat-map network (models/handle_net.onnx) on held-out simulated RGB-D scenes" \
  "handles_boxes|pipelines/examples/handle_from_boxes_rgbd.yaml|Handles in view: the box-based geometric handle step (fusion.measure_door) with the simulator's perfect boxes, same scenes"; do
  IFS='|' read -r suite pipeline title <<<"$entry"
  selected "$suite" || continue
  echo "accuracy: $suite: test scenes in $HANDLE_TEST" >&2
  /usr/bin/python3 -m learn.handle_data render --out "$HANDLE_TEST" --split test --scenes 88 \
    --seed 2 --lintel "$LINTEL" >&2
  eval_args=()
  mkdir -p "$WORK/$suite"
  for dir in "$HANDLE_TEST"/s[0-9]*; do
    [[ -d "$dir" && "$dir" != *.partial ]] || continue
    name=$(basename "$dir")
    "$LINTEL" run "$pipeline" --input "$dir" --output "$WORK/$suite/$name.jsonl" --quiet --threads 1 \
      >/dev/null
    eval_args+=(--gt "$dir" --pred "$WORK/$suite/$name.jsonl")
  done
  "$LINTEL" eval "${eval_args[@]}" --metrics handles --report "$WORK/report_$suite" |
    sed "s#$HANDLE_TEST/##g; s#$WORK/$suite/##g" | grep -v '^- `s[0-9]*` ← `s[0-9]*.jsonl`$' \
    >"$WORK/$suite.md"
  # The same runs split by the scene's depth model (sensor.yaml's description names it): how the
  # noise models of docs/sim.md differ for one set of weights.
  # The columns are those of eval's own table (its header, less distance and type).
  columns=$(grep -m1 '^| distance | type |' "$WORK/$suite.md" | cut -d'|' -f4-)
  { echo; echo "### By depth model (all distances, both types)"; echo
    echo "| depth model | scenes |$columns false handles |"
    echo "|---|---:|$(sed 's/[^|]*|/---:|/g' <<<"$columns")---|"
    for model in kinect tof lidar; do
      split_args=()
      for dir in "$HANDLE_TEST"/s[0-9]*; do
        grep -q "handle, $model depth" "$dir/sensor.yaml" 2>/dev/null || continue
        split_args+=(--gt "$dir" --pred "$WORK/$suite/$(basename "$dir").jsonl")
      done
      ((${#split_args[@]})) || continue
      report=$("$LINTEL" eval "${split_args[@]}" --metrics handles)
      row=$(grep '^| all | all |' <<<"$report" | cut -d'|' -f4-)
      false_handles=$(grep -o 'false handles): [0-9]* ([0-9.–]* %)' <<<"$report" | sed 's/false handles): //')
      echo "| $model | $((${#split_args[@]} / 4)) |$row $false_handles |"
    done; } >>"$WORK/$suite.md"
  sections+=("$suite|$pipeline|$title")
done

# docs/accuracy.md keeps one section per suite; a run of some suites replaces only theirs.
python3 - "$WORK" "${sections[@]}" <<'PY'
import re, sys, pathlib
work = pathlib.Path(sys.argv[1])
doc = pathlib.Path("docs/accuracy.md")
header = """# Accuracy

Produced by `bash scripts/accuracy.sh` (all suites) or `bash scripts/accuracy.sh SUITE`: each
scenario of the suite is simulated (`lintel sim SCENARIO --seed 1`), the suite's pipeline is run
on it (`lintel run PIPELINE --input DATASET`), and all runs are scored together by
`lintel eval --gt DATASET1 --pred RESULTS1 --gt DATASET2 --pred RESULTS2 ... --metrics SECTION`
(the section the suite's pipeline produces), which prints the papers' own tables (definitions and tolerances: docs/evaluation.md). The eval reports with
plots are left in `results/accuracy/report_SUITE/`.
"""
text = doc.read_text() if doc.exists() else header
if not text.startswith("# Accuracy"):
    text = header
for arg in sys.argv[2:]:
    suite, pipeline, title = arg.split("|", 2)
    runs = {suite: pipeline}
    body = (work / f"{suite}.md").read_text()
    body = body.replace("# lintel eval\n\n", "", 1)
    body = re.sub(r"^## ", "### ", body, flags=re.M)
    body = body.replace(str(work / suite) + "/", "")
    pipeline = runs[suite]
    section = f"<!-- suite {suite} -->\n## {title}\n\nCommand: `bash scripts/accuracy.sh {suite}` (pipeline: `{pipeline}`)\n\n{body.strip()}\n<!-- end {suite} -->\n"
    pattern = re.compile(rf"<!-- suite {suite} -->.*?<!-- end {suite} -->\n", re.S)
    if pattern.search(text):
        text = pattern.sub(lambda m: section, text)
    else:
        text = text.rstrip("\n") + "\n\n" + section
doc.write_text(text)
print(f"accuracy: wrote {doc}", file=sys.stderr)
PY
