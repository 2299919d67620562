# Open-doorway detection for a shared-control wheelchair with a Kinect-class depth camera
# (Derry & Argall; docs/doorway.md): depth cloud -> base frame -> doorway.detect.
#   lintel run pipelines/wheelchair_kinect.yaml --input DATASET --output results.jsonl
#   lintel run --robot wheelchair --input cloud.pcd --output results.jsonl   # sensor-frame PCD
# --input takes a .pcd file, a folder of .pcd files or a dataset folder (docs/formats.md);
# every frame writes a results line, with an empty `doorways` list when none is found.
version: 1
name: wheelchair_kinect
doc: Open doorways (centre on the floor, normal, width) from a depth cloud, wheelchair paper.
vars:
  min_width_m: 0.82   # τ_wmin (paper, ADA); other sources use 0.81
  max_width_m: 1.64   # τ_wmax (paper); other sources use 1.22
  stripe_height_m: 1.0
max_in_flight: 4
on_error: skip
source:
  id: input
  type: io.pcd_source
  params: {point_type: xyz}
nodes:
  - id: to_base
    type: cloud.transform
    inputs: {cloud: input.cloud, transform: input.T_base_sensor}
  - id: detect
    type: doorway.detect
    params:
      min_width_m: ${min_width_m}
      max_width_m: ${max_width_m}
      stripe_height_m: ${stripe_height_m}
    inputs: {cloud: to_base.cloud, T_base_sensor: input.T_base_sensor}
outputs:
  doorways: detect.doorways
