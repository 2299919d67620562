version: 1
name: handle_from_boxes_rgbd
doc: >
  The geometric handle step of the RGB-D Kalman pipeline, frame by frame and without the
  filter (fusion.measure_door, Kalman thesis 2.4): a door box and a handle box per frame (by
  default the simulator's labels in the dataset's labels/, i.e. perfect 2D boxes), the leaf
  plane from the depth inside the door box, and the handle as the points 1-12 cm in front of
  it inside the handle box. The baseline that pipelines/handle_cnn_rgbd.yaml is compared with
  in docs/accuracy.md ("Handles in view").
vars:
  labels: ${input}/labels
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
  - id: measure
    type: fusion.measure_door
    inputs: {depth: input.depth, camera: input.camera, boxes: detect.boxes}
outputs:
  doors: measure.doors
  boxes: detect.boxes
