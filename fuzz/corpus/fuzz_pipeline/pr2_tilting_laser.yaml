# Door and handle identification from a PR2 tilting laser (Rusu et al. 2009, sections IV-V):
# sensor -> base frame, crop to the space in front of the robot above the floor, door
# candidates (laser.doors), then the handle of each door from the full-resolution scan
# (laser.handles). The PR2 profile (robots/pr2.yaml) gives the laser pose for bare PCDs.
#   lintel run pipelines/pr2_tilting_laser.yaml --input DATASET --output results.jsonl
#   lintel run --robot pr2 --input scan.pcd --output results.jsonl
# --input takes a .pcd file, a folder of .pcd files or a dataset folder (docs/formats.md).
version: 1
name: pr2_tilting_laser
doc: Doors (state, opening angle) and handles from a tilting-laser scan with intensity.
vars:
  range_m: 5.0
  min_height_m: 1.5   # h_min: the robot's height
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.pcd_source
  params: {point_type: xyzi}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
  - id: crop
    type: cloud.crop_box
    params:
      min: [0.0, -3.0, 0.02]   # 2 cm above the floor: drops floor points
      max: ["${range_m}", 3.0, 2.6]
    inputs: {cloud: to_base.cloud}
  - id: doors
    type: laser.doors
    params:
      min_height_m: ${min_height_m}
      min_width_m: 0.75
      max_width_m: 1.4
    inputs: {cloud: crop.cloud, viewpoint: input.T_base_sensor}
  - id: handles
    type: laser.handles
    params: {h_d_m: 0.1, band_m: [0.75, 1.3], min_handle_points: 5}
    inputs: {cloud: crop.cloud, doors: doors.doors}
outputs:
  doors: handles.doors
  handles: handles.handles
