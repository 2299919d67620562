version: 1
name: anymal_rgbd_kalman
doc: >
  RGB-D door state estimation with a Kalman filter fused with odometry
  (../shared/papers/door-state-estimation-kalman.md, chapter 2; docs/fusion.md): per-frame door
  and handle boxes (recorded detector output or the simulator's labels, detect.box_file) select
  the target door against the re-projection of the filter's state (validation box, IoU >= 0.5,
  strategy conservative | bold | aggressive | dummy); the depth inside the box gives a door
  measurement (plane, edges, centre, normal, width, height, handle), moved into the world by the
  odometry and fused block-wise. Writes the target door (doors[0], base frame, with its `track`
  extension), and the selected and validation boxes.
  The box files are a variable, by default the input dataset's labels/ (a `lintel sim`
  dataset's labels, or a detector's boxes written there): --var labels=FOLDER for others.
  --set tracker.strategy=bold picks another strategy; --set tracker.initial_roi=[x0,y0,x1,y1]
  marks the target in the first frame (default: the best-scoring door detection).
  pipelines/anymal_rgbd_kalman_onnx.yaml runs a YOLO ONNX model instead of box files.
vars:
  labels: ${input}/labels     # folder of per-frame box files (YOLO txt or JSON)
  strategy: conservative
  iou_threshold: 0.5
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
