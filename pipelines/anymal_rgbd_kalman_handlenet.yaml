version: 1
name: anymal_rgbd_kalman_handlenet
doc: >
  pipelines/anymal_rgbd_kalman.yaml with the handle from lintel's handle heat-map network
  (detect.handle_heatmap, models/handle_net.onnx; params as in pipelines/handle_cnn_rgbd.yaml)
  instead of the handle box (docs/fusion.md, "Handles from the heat-map network"): the
  tracker's handle measurement of a frame is the best-scoring network handle standing 0-0.15 m
  in front of the measured leaf plane and within the leaf's extent (handle_source auto), and
  the box-based handle when none qualifies. Door boxes as in anymal_rgbd_kalman.yaml (the
  input dataset's labels/ by default, --var labels=FOLDER for others). The model is trained and
  exported by scripts/train_handle_net.sh (--var model=FILE.onnx for another).
vars:
  labels: ${input}/labels     # folder of per-frame box files (YOLO txt or JSON)
  strategy: conservative
  iou_threshold: 0.5
  model: ${pipeline_dir}/../models/handle_net.onnx
  min_score: 0.5
  max_handles: 1
  handle_source: auto
max_in_flight: 4
source:
  id: input
  type: io.rgbd_source
nodes:
  - id: detect
    type: detect.box_file
    params:
      path: ${labels}
    inputs: {image: input.color}
  - id: handle_net
    type: detect.handle_heatmap
    params:
      model: ${model}
      input_size: [448, 448]
      resize: stretch              # learn/handle_data.py stretches each frame to 448 x 448
      swap_rb: true
      input_channels: rgbd
      depth_max_m: 8.0             # learn/handle_net.py DEPTH_MAX_M
      activation: none             # channel 0 is a sigmoid output
      quaternion_order: xyzw
      min_score: ${min_score}
      max_handles: ${max_handles}
    inputs: {image: input.color, depth: input.depth, camera: input.camera}
  - id: tracker
    type: fusion.door_tracker
    params:
      strategy: ${strategy}
      iou_threshold: ${iou_threshold}
      handle_source: ${handle_source}
    inputs: {boxes: detect.boxes, depth: input.depth, camera: input.camera,
             odometry: input.T_world_base, handles: handle_net.handles}
outputs:
  doors: tracker.doors
  boxes: tracker.boxes
  handles: handle_net.handles
