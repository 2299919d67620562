# Door, handle, cabinet-door and refrigerator-door boxes in any photo from lintel's own learned
# detector (docs/learn.md; model card: docs/model_card.md): each photo is letterboxed to the
# network's 448 x 448 input, run by OpenCV DNN (detect.onnx), decoded, filtered by score, per-class
# NMS, and the boxes mapped back into the photo's pixels. The default photo pipeline,
# pipelines/image_doors.yaml, stays the geometric line-pair stage of the DRC poster: this model's
# door F1 on DoorDetect dev (0.362) is not twice that stage's (0.217; docs/learn.md).
#   lintel run pipelines/image_doors_learned.yaml --input photo.jpg --output results.jsonl
#   lintel run pipelines/image_doors_learned.yaml --input photos/ --output results.jsonl
#   lintel eval --gt photos/ --pred results.jsonl --metrics boxes     # YOLO labels beside them
#   lintel run pipelines/image_doors_learned.yaml --input photos/ --output r.jsonl --var overlay_dir=out/
# --input takes one photo, a folder of photos (JPEG/PNG, any size) or a dataset folder's colour
# camera; every photo writes a results line with `source` naming it and an empty `boxes` list
# when nothing is found. The score threshold was chosen on DoorDetect dev (docs/learn.md).
version: 1
name: image_doors_learned
doc: Door, handle, cabinet-door and refrigerator-door boxes from lintel's learned detector.
vars:
  model: ${pipeline_dir}/../models/doors_lintel.onnx   # static 448 x 448 input
  score_threshold: 0.25           # used only when class_score_thresholds is []
  class_score_thresholds: [0.10, 0.15, 0.25, 0.35]   # door, handle, cabinet door, refrigerator door (dev)
  nms_iou: 0.5
  overlay_dir: ""                # a folder switches the overlay pictures on
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.image_source
nodes:
  - id: detect
    type: detect.onnx
    params:
      model: ${model}
      input_size: [448, 448]
      layout: v8
      classes: "door,handle,cabinet door,refrigerator door"
      score_threshold: ${score_threshold}
      class_score_thresholds: ${class_score_thresholds}
      nms_iou: ${nms_iou}
    inputs: {image: input.image}
  - id: overlay
    type: io.overlay_sink
    params: {path: "${overlay_dir}"}
    inputs: {image: input.image, boxes: detect.boxes}
outputs:
  boxes: detect.boxes   # the photo's pixels
