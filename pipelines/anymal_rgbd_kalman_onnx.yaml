version: 1
name: anymal_rgbd_kalman_onnx
doc: >
  pipelines/anymal_rgbd_kalman.yaml with a live detector: a YOLOv5/v8 ONNX model with classes
  door and handle (--var model=FILE.onnx) run by OpenCV DNN on each colour image (detect.onnx),
  in place of recorded box files. Everything after the detector is the same (docs/fusion.md).
vars:
  model: door_handle_yolo.onnx
  score_threshold: 0.25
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
      classes: "door,handle"
      score_threshold: ${score_threshold}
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
