version: 1
name: anymal_rgbd_kalman_onnx
doc: >
  pipelines/anymal_rgbd_kalman.yaml with a live detector: lintel's shipped door / handle model
  (models/doors_lintel.onnx, docs/learn.md; another YOLOv8-layout model with the same four
  classes: --var model=FILE.onnx) run by OpenCV DNN on each colour image (detect.onnx), its door
  and handle boxes in place of recorded box files. Everything after the detector is the same
  (docs/fusion.md).
vars:
  model: ${pipeline_dir}/../models/doors_lintel.onnx
  score_threshold: 0.25           # for a model without per-class thresholds
  class_score_thresholds: [0.10, 0.15, 0.25, 0.35]   # door, handle, cabinet door, refrigerator door (dev)
  strategy: conservative
  iou_threshold: 0.5
max_in_flight: 4
source:
  id: input
  type: io.rgbd_source
nodes:
  - id: detect
    type: detect.onnx
    params:
      model: ${model}
      input_size: [448, 448]
      layout: v8
      classes: "door,handle,cabinet door,refrigerator door"
      class_filter: "door,handle"   # the tracker takes doors and handles
      score_threshold: ${score_threshold}
      class_score_thresholds: ${class_score_thresholds}
    inputs: {image: input.color}
  - id: tracker
    type: fusion.door_tracker
    params:
      strategy: ${strategy}
      iou_threshold: ${iou_threshold}
    inputs: {boxes: detect.boxes, depth: input.depth, camera: input.camera,
             odometry: input.T_world_base}
outputs:
  doors: tracker.doors
  boxes: tracker.boxes
